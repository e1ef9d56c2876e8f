#include "DistributionParamsForm.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QSignalBlocker>
#include <QSpinBox>

namespace {

// libhair's bound for parameter lengths (validate_params), in cm.
constexpr double maxLength = 1e9;

} // namespace

DistributionParamsForm::DistributionParamsForm(QWidget* parent)
    : QWidget(parent), layout_(new QFormLayout(this))
{
    density_ = new QDoubleSpinBox(this);
    density_->setObjectName(QStringLiteral("density"));
    density_->setRange(0.0, 2000.0);
    density_->setDecimals(1);
    density_->setSingleStep(10.0);
    density_->setSuffix(tr(" strands/cm²"));
    density_->setToolTip(tr("Hair strands per square centimetre of scalp (0 to 2000)"));

    lengthSd_ = new QDoubleSpinBox(this);
    lengthSd_->setObjectName(QStringLiteral("lengthSd"));
    lengthSd_->setRange(0.0, 100.0);
    lengthSd_->setDecimals(2);
    lengthSd_->setSingleStep(0.5);
    lengthSd_->setSuffix(tr(" %"));
    lengthSd_->setToolTip(
        tr("Standard deviation of the strands' lengths, in % of the key strand's length"));

    maxOffset_ = lengthBox_("maxOffset", tr("Largest distance of a strand from the key strand at "
                                            "its first control point"));
    offsetGrowth_ = lengthBox_("offsetGrowth", tr("Distance added to a strand's offset at each "
                                                  "further control point"));
    shapeVariation_ = lengthBox_(
        "shapeVariation", tr("Random displacement of each strand's control points (0 = off)"));

    samplesPerSegment_ = new QSpinBox(this);
    samplesPerSegment_->setObjectName(QStringLiteral("samplesPerSegment"));
    samplesPerSegment_->setRange(1, 64);
    samplesPerSegment_->setToolTip(tr("Points per segment between two control points (1 to 64)"));

    parameterization_ = new QComboBox(this);
    parameterization_->setObjectName(QStringLiteral("parameterization"));
    parameterization_->addItem(tr("Uniform"), static_cast<int>(hair::Parameterization::Uniform));
    parameterization_->addItem(tr("Centripetal"),
                               static_cast<int>(hair::Parameterization::Centripetal));
    parameterization_->setToolTip(tr("How the key strand's curve passes through its points"));

    rootSampling_ = new QComboBox(this);
    rootSampling_->setObjectName(QStringLiteral("rootSampling"));
    rootSampling_->addItem(tr("Uniform"), static_cast<int>(hair::RootSampling::Uniform));
    rootSampling_->addItem(tr("Blue noise"), static_cast<int>(hair::RootSampling::BlueNoise));
    rootSampling_->setToolTip(tr("How strand roots spread over the wisp's triangles"));

    for (QAbstractSpinBox* box :
         {static_cast<QAbstractSpinBox*>(density_), static_cast<QAbstractSpinBox*>(lengthSd_),
          static_cast<QAbstractSpinBox*>(maxOffset_), static_cast<QAbstractSpinBox*>(offsetGrowth_),
          static_cast<QAbstractSpinBox*>(shapeVariation_),
          static_cast<QAbstractSpinBox*>(samplesPerSegment_)})
        box->setKeyboardTracking(false);

    layout_->addRow(tr("Density"), density_);
    layout_->addRow(tr("Length variation"), lengthSd_);
    layout_->addRow(tr("Initial offset"), maxOffset_);
    layout_->addRow(tr("Offset growth"), offsetGrowth_);
    layout_->addRow(tr("Shape variation"), shapeVariation_);
    layout_->addRow(tr("Samples per segment"), samplesPerSegment_);
    layout_->addRow(tr("Curve"), parameterization_);
    layout_->addRow(tr("Root sampling"), rootSampling_);

    const auto onDouble = [this](QDoubleSpinBox* box, double hair::DistributionParams::*field,
                                 double divisor) {
        connect(box, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
                [this, field, divisor](double v) {
                    hair::DistributionParams p = params_;
                    p.*field = v / divisor;
                    edited_(p);
                });
    };
    onDouble(density_, &hair::DistributionParams::density, 1.0);
    onDouble(lengthSd_, &hair::DistributionParams::length_sd, 100.0);
    onDouble(maxOffset_, &hair::DistributionParams::max_offset, 1.0);
    onDouble(offsetGrowth_, &hair::DistributionParams::offset_growth, 1.0);
    onDouble(shapeVariation_, &hair::DistributionParams::shape_variation, 1.0);
    connect(samplesPerSegment_, qOverload<int>(&QSpinBox::valueChanged), this, [this](int v) {
        hair::DistributionParams p = params_;
        p.samples_per_segment = v;
        edited_(p);
    });
    connect(parameterization_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
        hair::DistributionParams p = params_;
        p.parameterization =
            static_cast<hair::Parameterization>(parameterization_->currentData().toInt());
        edited_(p);
    });
    connect(rootSampling_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
        hair::DistributionParams p = params_;
        p.root_sampling = static_cast<hair::RootSampling>(rootSampling_->currentData().toInt());
        edited_(p);
    });
    buildShapeGroup_();
}

QDoubleSpinBox* DistributionParamsForm::shapeBox_(const char* name, double lo, double hi,
                                                  int decimals, double step, const QString& suffix,
                                                  const QString& tip)
{
    auto* box = new QDoubleSpinBox(this);
    box->setObjectName(QString::fromLatin1(name));
    box->setRange(lo, hi);
    box->setDecimals(decimals);
    box->setSingleStep(step);
    box->setSuffix(suffix);
    box->setToolTip(tip);
    box->setKeyboardTracking(false);
    return box;
}

void DistributionParamsForm::buildShapeGroup_()
{
    auto* group = new QGroupBox(tr("Shape"), this);
    group->setObjectName(QStringLiteral("shapeGroup"));
    group->setToolTip(tr("Shape operators, applied to every strand of the wisp before it is cut "
                         "to its length (all off: the paper's model)"));
    auto* form = new QFormLayout(group);
    const auto check = [this](const char* name, const QString& text, const QString& tip) {
        auto* box = new QCheckBox(text, this);
        box->setObjectName(QString::fromLatin1(name));
        box->setToolTip(tip);
        return box;
    };
    // Smallest lengths: libhair wants them positive; the boxes' smallest step.
    curlEnabled_ =
        check("curlEnabled", tr("Curl"), tr("Strands wind on a helix about the key strand"));
    curlRadius_ =
        shapeBox_("curlRadius", 0.001, maxLength, 3, 0.05, tr(" cm"), tr("Radius of the helix"));
    curlPitch_ = shapeBox_("curlPitch", 0.001, maxLength, 3, 0.1, tr(" cm"),
                           tr("Length of key strand per turn of the helix"));
    curlShared_ = check("curlSharedPhase", tr("Curl in step"),
                        tr("All strands of the wisp start their curl at the same angle (off: each "
                           "strand its own)"));
    waveEnabled_ =
        check("waveEnabled", tr("Wave"), tr("Strands wave across the key strand in a plane"));
    waveAmplitude_ = shapeBox_("waveAmplitude", 0.001, maxLength, 3, 0.05, tr(" cm"),
                               tr("Amplitude of the wave"));
    waveWavelength_ = shapeBox_("waveWavelength", 0.001, maxLength, 3, 0.1, tr(" cm"),
                                tr("Length of key strand per period of the wave"));
    waveShared_ =
        check("waveSharedPhase", tr("Wave in step"),
              tr("All strands of the wisp wave in step (off: each strand its own phase)"));
    twistEnabled_ =
        check("twistEnabled", tr("Twist"), tr("The strands' offsets turn about the key strand"));
    twistTurns_ = shapeBox_("twistTurns", -1000.0, 1000.0, 3, 0.05, tr(" turns/cm"),
                            tr("Turns per cm of key strand (negative: the other way)"));
    clumpEnabled_ = check("clumpEnabled", tr("Clump"),
                          tr("Strands are drawn towards the key strand near the tips"));
    clumpStrength_ = shapeBox_("clumpStrength", 0.0, 100.0, 1, 5.0, tr(" %"),
                               tr("How far the tips are drawn in (100 %: onto the key strand)"));
    clumpStart_ = shapeBox_("clumpStart", 0.0, 99.9, 1, 5.0, tr(" %"),
                            tr("Where the clump begins, in % of the key strand's length"));
    clumpExponent_ =
        shapeBox_("clumpExponent", 0.1, 10.0, 2, 0.25, QString(),
                  tr("Profile exponent: above 1 the clump gathers late, below 1 early"));
    frizzEnabled_ = check("frizzEnabled", tr("Frizz"),
                          tr("Smooth noise across the key strand, growing towards the tips"));
    frizzAmplitude_ = shapeBox_("frizzAmplitude", 0.001, maxLength, 3, 0.01, tr(" cm"),
                                tr("RMS of the noise at the tips"));
    frizzFrequency_ = shapeBox_("frizzFrequency", 0.001, 1000.0, 3, 0.25, tr(" /cm"),
                                tr("Mean cycles of the noise per cm of key strand"));

    form->addRow(curlEnabled_);
    form->addRow(tr("Radius"), curlRadius_);
    form->addRow(tr("Pitch"), curlPitch_);
    form->addRow(curlShared_);
    form->addRow(waveEnabled_);
    form->addRow(tr("Amplitude"), waveAmplitude_);
    form->addRow(tr("Wavelength"), waveWavelength_);
    form->addRow(waveShared_);
    form->addRow(twistEnabled_);
    form->addRow(tr("Turns"), twistTurns_);
    form->addRow(clumpEnabled_);
    form->addRow(tr("Strength"), clumpStrength_);
    form->addRow(tr("Start"), clumpStart_);
    form->addRow(tr("Exponent"), clumpExponent_);
    form->addRow(frizzEnabled_);
    form->addRow(tr("Amplitude"), frizzAmplitude_);
    form->addRow(tr("Frequency"), frizzFrequency_);
    layout_->addRow(group);

    // Each control edits one field of a copy of the shown params: one paramsEdited each.
    const auto onCheck = [this](QCheckBox* box, auto apply) {
        connect(box, &QCheckBox::toggled, this, [this, apply](bool on) {
            hair::DistributionParams p = params_;
            apply(p.shape, on);
            edited_(p);
        });
    };
    const auto onValue = [this](QDoubleSpinBox* box, auto apply) {
        connect(box, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
                [this, apply](double v) {
                    hair::DistributionParams p = params_;
                    apply(p.shape, v);
                    edited_(p);
                });
    };
    using S = hair::ShapeOperators;
    const auto phase = [](bool shared) {
        return shared ? hair::ShapePhase::Shared : hair::ShapePhase::Random;
    };
    onCheck(curlEnabled_, [](S& s, bool on) { s.curl.enabled = on; });
    onValue(curlRadius_, [](S& s, double v) { s.curl.radius = v; });
    onValue(curlPitch_, [](S& s, double v) { s.curl.pitch = v; });
    onCheck(curlShared_, [phase](S& s, bool on) { s.curl.phase = phase(on); });
    onCheck(waveEnabled_, [](S& s, bool on) { s.wave.enabled = on; });
    onValue(waveAmplitude_, [](S& s, double v) { s.wave.amplitude = v; });
    onValue(waveWavelength_, [](S& s, double v) { s.wave.wavelength = v; });
    onCheck(waveShared_, [phase](S& s, bool on) { s.wave.phase = phase(on); });
    onCheck(twistEnabled_, [](S& s, bool on) { s.twist.enabled = on; });
    onValue(twistTurns_, [](S& s, double v) { s.twist.turns_per_cm = v; });
    onCheck(clumpEnabled_, [](S& s, bool on) { s.clump.enabled = on; });
    onValue(clumpStrength_, [](S& s, double v) { s.clump.strength = v / 100.0; });
    onValue(clumpStart_, [](S& s, double v) { s.clump.start = v / 100.0; });
    onValue(clumpExponent_, [](S& s, double v) { s.clump.exponent = v; });
    onCheck(frizzEnabled_, [](S& s, bool on) { s.frizz.enabled = on; });
    onValue(frizzAmplitude_, [](S& s, double v) { s.frizz.amplitude = v; });
    onValue(frizzFrequency_, [](S& s, double v) { s.frizz.frequency = v; });
}

void DistributionParamsForm::showShape_(const hair::ShapeOperators& s)
{
    curlEnabled_->setChecked(s.curl.enabled);
    curlRadius_->setValue(s.curl.radius);
    curlPitch_->setValue(s.curl.pitch);
    curlShared_->setChecked(s.curl.phase == hair::ShapePhase::Shared);
    waveEnabled_->setChecked(s.wave.enabled);
    waveAmplitude_->setValue(s.wave.amplitude);
    waveWavelength_->setValue(s.wave.wavelength);
    waveShared_->setChecked(s.wave.phase == hair::ShapePhase::Shared);
    twistEnabled_->setChecked(s.twist.enabled);
    twistTurns_->setValue(s.twist.turns_per_cm);
    clumpEnabled_->setChecked(s.clump.enabled);
    clumpStrength_->setValue(s.clump.strength * 100.0);
    clumpStart_->setValue(s.clump.start * 100.0);
    clumpExponent_->setValue(s.clump.exponent);
    frizzEnabled_->setChecked(s.frizz.enabled);
    frizzAmplitude_->setValue(s.frizz.amplitude);
    frizzFrequency_->setValue(s.frizz.frequency);
    for (QWidget* w : {static_cast<QWidget*>(curlRadius_), static_cast<QWidget*>(curlPitch_),
                       static_cast<QWidget*>(curlShared_)})
        w->setEnabled(s.curl.enabled);
    for (QWidget* w : {static_cast<QWidget*>(waveAmplitude_),
                       static_cast<QWidget*>(waveWavelength_), static_cast<QWidget*>(waveShared_)})
        w->setEnabled(s.wave.enabled);
    twistTurns_->setEnabled(s.twist.enabled);
    for (QWidget* w : {clumpStrength_, clumpStart_, clumpExponent_})
        w->setEnabled(s.clump.enabled);
    for (QWidget* w : {frizzAmplitude_, frizzFrequency_})
        w->setEnabled(s.frizz.enabled);
}

QDoubleSpinBox* DistributionParamsForm::lengthBox_(const char* name, const QString& tip)
{
    auto* box = new QDoubleSpinBox(this);
    box->setObjectName(QString::fromLatin1(name));
    box->setRange(0.0, maxLength);
    box->setDecimals(3);
    box->setSingleStep(0.01);
    // Parameter lengths are centimetres on every head; libhair converts them to head units.
    box->setSuffix(tr(" cm"));
    box->setToolTip(tip);
    return box;
}

void DistributionParamsForm::setParams(const hair::DistributionParams& params)
{
    params_ = params;
    loading_ = true;
    density_->setValue(params.density);
    lengthSd_->setValue(params.length_sd * 100.0);
    maxOffset_->setValue(params.max_offset);
    offsetGrowth_->setValue(params.offset_growth);
    shapeVariation_->setValue(params.shape_variation);
    samplesPerSegment_->setValue(params.samples_per_segment);
    parameterization_->setCurrentIndex(
        parameterization_->findData(static_cast<int>(params.parameterization)));
    rootSampling_->setCurrentIndex(rootSampling_->findData(static_cast<int>(params.root_sampling)));
    showShape_(params.shape);
    loading_ = false;
}

void DistributionParamsForm::edited_(hair::DistributionParams changed)
{
    if (loading_ || changed == params_)
        return;
    emit paramsEdited(changed);
}
