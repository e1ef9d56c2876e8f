#include "FitWispsDialog.h"

#include <algorithm>

#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include "SeedEdit.h"
#include "hair/base/errors.h"

FitWispsDialog::FitWispsDialog(const QString& referenceName, std::uint64_t strands, int wisps,
                               QWidget* parent)
    : QDialog(parent), strands_(strands)
{
    setObjectName(QStringLiteral("fitWispsDialog"));
    setWindowTitle(tr("Fit Wisps to Reference"));
    const hair::FitOptions defaults;

    auto* about = new QLabel(tr("Finds K wisps in <b>%1</b> (%2 strands): the strands are "
                                "clustered by root and shape into wisps of connected scalp "
                                "triangles, and each wisp's key strand and distribution fitted, "
                                "as <tt>hairgen fit</tt> does.")
                                 .arg(referenceName.toHtmlEscaped())
                                 .arg(strands),
                             this);
    about->setWordWrap(true);

    auto* form = new QFormLayout;
    wisps_ = new QSpinBox(this);
    wisps_->setObjectName(QStringLiteral("fitWispCount"));
    wisps_->setRange(1, 1'000'000);
    wisps_->setValue(std::max(1, wisps));
    wisps_->setToolTip(tr("K: how many wisps the reference is divided into (hairgen fit --wisps)"));
    form->addRow(tr("&Wisps (K):"), wisps_);

    seed_ = new SeedEdit(this);
    seed_->setObjectName(QStringLiteral("fitSeed"));
    seed_->setSeed(defaults.seed);
    seed_->setToolTip(
        tr("Seeds the clustering, and becomes the style's seed (hairgen fit --seed)"));
    form->addRow(tr("&Seed:"), seed_);

    rootTolerance_ = new QDoubleSpinBox(this);
    rootTolerance_->setObjectName(QStringLiteral("fitRootTolerance"));
    rootTolerance_->setRange(0.0, 100.0);
    rootTolerance_->setDecimals(3);
    rootTolerance_->setSingleStep(0.05);
    rootTolerance_->setSuffix(tr(" cm"));
    rootTolerance_->setValue(defaults.root_tolerance_cm);
    rootTolerance_->setToolTip(tr("A root farther than this from the scalp is off it: left out, "
                                  "or snapped onto the scalp (hairgen fit --root-tolerance)"));
    form->addRow(tr("&Root tolerance:"), rootTolerance_);

    snap_ = new QCheckBox(tr("S&nap roots off the scalp onto it"), this);
    snap_->setObjectName(QStringLiteral("fitSnapRoots"));
    snap_->setChecked(defaults.snap_roots);
    snap_->setToolTip(tr("Captured files often sit a few mm above the scalp: move those strands "
                         "onto it instead of leaving them out (hairgen fit --snap-roots)"));
    form->addRow(QString(), snap_);

    key_ = new QComboBox(this);
    key_->setObjectName(QStringLiteral("fitKeyEstimate"));
    key_->addItem(tr("Mean of its strands"), static_cast<int>(hair::KeyEstimate::Mean));
    key_->addItem(tr("Medoid (its most central strand)"),
                  static_cast<int>(hair::KeyEstimate::Medoid));
    key_->setToolTip(tr("What each key strand follows: the mean of the wisp's strands at matched "
                        "arc lengths, or its most central real strand (hairgen fit --key)"));
    form->addRow(tr("&Key strand follows:"), key_);

    keyTolerance_ = new QDoubleSpinBox(this);
    keyTolerance_->setObjectName(QStringLiteral("fitKeyTolerance"));
    keyTolerance_->setRange(0.0, 100.0);
    keyTolerance_->setDecimals(4);
    keyTolerance_->setSingleStep(0.01);
    keyTolerance_->setSuffix(tr(" cm"));
    keyTolerance_->setValue(defaults.key_tolerance_cm);
    keyTolerance_->setToolTip(tr("RMS distance within which a key strand follows its wisp's "
                                 "central strand, with the fewest control points "
                                 "(hairgen fit --key-tolerance)"));
    form->addRow(tr("Key &tolerance:"), keyTolerance_);

    restarts_ = new QSpinBox(this);
    restarts_->setObjectName(QStringLiteral("fitRestarts"));
    restarts_->setRange(1, 1000);
    restarts_->setValue(defaults.restarts);
    restarts_->setToolTip(tr("Clusterings from different seeds; the one of least energy is kept"));
    form->addRow(tr("R&estarts:"), restarts_);

    shapeWeight_ = new QDoubleSpinBox(this);
    shapeWeight_->setObjectName(QStringLiteral("fitShapeWeight"));
    shapeWeight_->setRange(0.001, 1000.0);
    shapeWeight_->setDecimals(3);
    shapeWeight_->setValue(defaults.shape_weight);
    shapeWeight_->setToolTip(tr("Weight of shape against root position: strands whose shapes "
                                "differ by 1 cm RMS are as far apart as roots this many cm apart"));
    form->addRow(tr("Shape &weight:"), shapeWeight_);

    auto* note = new QLabel(tr("Fit replaces the style's wisps, seed and settings with the fit, "
                               "as one step that Edit > Undo takes back, then compares the style "
                               "with the reference (Comparison tab)."),
                            this);
    note->setWordWrap(true);
    status_ = new QLabel(this);
    status_->setObjectName(QStringLiteral("fitStatus"));
    status_->setWordWrap(true);
    status_->setStyleSheet(QStringLiteral("color: #a02020"));

    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    buttons->button(QDialogButtonBox::Ok)->setText(tr("&Fit"));
    buttons->button(QDialogButtonBox::Ok)->setObjectName(QStringLiteral("fitOk"));
    connect(buttons, &QDialogButtonBox::accepted, this, &FitWispsDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);

    auto* layout = new QVBoxLayout(this);
    layout->addWidget(about);
    layout->addLayout(form);
    layout->addWidget(note);
    layout->addWidget(status_);
    layout->addWidget(buttons);
    setMinimumWidth(440);

    connect(wisps_, qOverload<int>(&QSpinBox::valueChanged), this, &FitWispsDialog::update_);
    update_();
}

hair::FitOptions FitWispsDialog::options() const
{
    hair::FitOptions o;
    o.wisps = wisps_->value();
    o.seed = seed_->seed();
    o.root_tolerance_cm = rootTolerance_->value();
    o.snap_roots = snap_->isChecked();
    o.key = static_cast<hair::KeyEstimate>(key_->currentData().toInt());
    o.key_tolerance_cm = keyTolerance_->value();
    o.restarts = restarts_->value();
    o.shape_weight = shapeWeight_->value();
    return o;
}

void FitWispsDialog::setOptions(const hair::FitOptions& o)
{
    wisps_->setValue(o.wisps);
    seed_->setSeed(o.seed);
    rootTolerance_->setValue(o.root_tolerance_cm);
    snap_->setChecked(o.snap_roots);
    key_->setCurrentIndex(key_->findData(static_cast<int>(o.key)));
    keyTolerance_->setValue(o.key_tolerance_cm);
    restarts_->setValue(o.restarts);
    shapeWeight_->setValue(o.shape_weight);
    update_();
}

QString FitWispsDialog::problem() const
{
    if (static_cast<std::uint64_t>(wisps_->value()) > strands_)
        return tr("%1 wisps from %2 reference strands: a wisp needs a strand of its own.")
            .arg(wisps_->value())
            .arg(strands_);
    try
    {
        hair::validate_fit_options(options());
    }
    catch (const hair::HairError& e)
    {
        return QString::fromStdString(e.what());
    }
    return {};
}

void FitWispsDialog::update_()
{
    status_->setText(problem());
}

void FitWispsDialog::accept()
{
    const QString why = problem();
    status_->setText(why);
    if (why.isEmpty())
        QDialog::accept();
}
