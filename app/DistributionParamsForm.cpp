#include "DistributionParamsForm.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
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
    loading_ = false;
}

void DistributionParamsForm::edited_(hair::DistributionParams changed)
{
    if (loading_ || changed == params_)
        return;
    emit paramsEdited(changed);
}
