#include "StyleSettingsDock.h"

#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QCheckBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QLabel>
#include <QScrollArea>
#include <QSpinBox>
#include <QVBoxLayout>

#include "DistributionParamsForm.h"
#include "SeedEdit.h"
#include "StyleSession.h"
#include "VerticalScrollArea.h"

namespace {

QString formatVector(const glm::dvec3& v)
{
    return QStringLiteral("(%1, %2, %3)")
        .arg(v.x, 0, 'g', 4)
        .arg(v.y, 0, 'g', 4)
        .arg(v.z, 0, 'g', 4);
}

QLabel* infoLabel(const char* name, QWidget* parent)
{
    auto* label = new QLabel(parent);
    label->setObjectName(QString::fromLatin1(name));
    label->setTextInteractionFlags(Qt::TextSelectableByMouse);
    label->setWordWrap(true);
    return label;
}

} // namespace

StyleSettingsDock::StyleSettingsDock(StyleSession* session, QWidget* parent)
    : QDockWidget(tr("Style Settings"), parent), session_(session)
{
    setObjectName(QStringLiteral("StyleSettingsDock"));
    auto* body = new QWidget(this);
    auto* layout = new QVBoxLayout(body);

    auto* defaults = new QGroupBox(tr("Defaults for new wisps"), body);
    auto* defaultsLayout = new QVBoxLayout(defaults);
    form_ = new DistributionParamsForm(defaults);
    defaultsLayout->addWidget(form_);
    newWispLength_ = new QDoubleSpinBox(form_);
    newWispLength_->setObjectName(QStringLiteral("newWispLength"));
    newWispLength_->setRange(0.001, 1e9);
    newWispLength_->setDecimals(3);
    newWispLength_->setSingleStep(0.5);
    newWispLength_->setKeyboardTracking(false);
    // Centimetres on every head, like the parameter lengths; libhair converts to head units.
    newWispLength_->setSuffix(tr(" cm"));
    newWispLength_->setToolTip(tr("Length of a new wisp's key strand, in centimetres"));
    newWispControlPoints_ = new QSpinBox(form_);
    newWispControlPoints_->setObjectName(QStringLiteral("newWispControlPoints"));
    newWispControlPoints_->setRange(2, 1000);
    newWispControlPoints_->setKeyboardTracking(false);
    newWispControlPoints_->setToolTip(tr("Control points of a new wisp's key strand"));
    form_->formLayout()->addRow(tr("Key strand length"), newWispLength_);
    form_->formLayout()->addRow(tr("Control points"), newWispControlPoints_);
    layout->addWidget(defaults);

    auto* style = new QGroupBox(tr("Style"), body);
    auto* styleLayout = new QFormLayout(style);
    styleSeed_ = new SeedEdit(style);
    styleSeed_->setObjectName(QStringLiteral("styleSeed"));
    styleSeed_->setToolTip(
        tr("The style's random seed: another value gives every wisp other strands"));
    styleLayout->addRow(tr("Seed"), styleSeed_);
    keepOutside_ = new QCheckBox(tr("Keep hair out of the head"), style);
    keepOutside_->setObjectName(QStringLiteral("keepOutside"));
    keepOutside_->setToolTip(
        tr("Member points that their offsets put inside the head, and key strand control points "
           "moved into it, are moved out to the margin along the surface normal"));
    headMargin_ = new QDoubleSpinBox(style);
    headMargin_->setObjectName(QStringLiteral("headMargin"));
    headMargin_->setRange(0.0, hair::max_head_margin_cm);
    headMargin_->setDecimals(3);
    headMargin_->setSingleStep(0.05);
    headMargin_->setKeyboardTracking(false);
    headMargin_->setSuffix(tr(" cm"));
    headMargin_->setToolTip(tr("How far outside the head's surface moved points are put, in cm"));
    styleLayout->addRow(keepOutside_);
    styleLayout->addRow(tr("Margin"), headMargin_);
    layout->addWidget(style);

    auto* head = new QGroupBox(tr("Head"), body);
    auto* headLayout = new QFormLayout(head);
    headFile_ = infoLabel("headFile", head);
    headUnits_ = infoLabel("headUnits", head);
    headTriangles_ = infoLabel("headTriangles", head);
    scalpArea_ = infoLabel("scalpArea", head);
    symmetryPlane_ = infoLabel("symmetryPlane", head);
    headLayout->addRow(tr("File"), headFile_);
    headLayout->addRow(tr("Units"), headUnits_);
    headLayout->addRow(tr("Triangles"), headTriangles_);
    headLayout->addRow(tr("Scalp area"), scalpArea_);
    headLayout->addRow(tr("Symmetry plane"), symmetryPlane_);
    layout->addWidget(head);
    layout->addStretch(1);
    // The shape operators make the defaults taller than a small screen: the dock scrolls.
    auto* scroll = verticalScrollArea(this, body);
    scroll->setObjectName(QStringLiteral("styleSettingsScroll"));
    setWidget(scroll);

    connect(form_, &DistributionParamsForm::paramsEdited, this,
            [this](const hair::DistributionParams& p) {
                hair::StyleDefaults d = session_->document().defaults;
                d.params = p;
                editDefaults_(d);
            });
    connect(newWispLength_, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
            [this](double v) {
                hair::StyleDefaults d = session_->document().defaults;
                d.new_wisp_length = v;
                editDefaults_(d);
            });
    connect(newWispControlPoints_, qOverload<int>(&QSpinBox::valueChanged), this, [this](int v) {
        hair::StyleDefaults d = session_->document().defaults;
        d.new_wisp_control_points = v;
        editDefaults_(d);
    });
    connect(styleSeed_, &SeedEdit::seedEdited, this, [this](std::uint64_t seed) {
        if (!session_->setStyleSeed(seed))
            refresh_();
    });
    connect(keepOutside_, &QCheckBox::toggled, this, [this] { editCollision_(); });
    connect(headMargin_, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
            [this] { editCollision_(); });
    connect(session_, &StyleSession::documentReset, this, [this] {
        refresh_();
        refreshHead_();
    });
    connect(session_, &StyleSession::defaultsChanged, this, &StyleSettingsDock::refresh_);
    refresh_();
    refreshHead_();
}

void StyleSettingsDock::editDefaults_(const hair::StyleDefaults& defaults)
{
    if (loading_ || !session_->hasHead() || defaults == session_->document().defaults)
        return;
    if (!session_->setDefaults(defaults))
        refresh_();
}

void StyleSettingsDock::editCollision_()
{
    if (loading_ || !session_->hasHead())
        return;
    const hair::HeadCollision c{keepOutside_->isChecked(), headMargin_->value()};
    if (c == session_->document().collision)
        return;
    if (!session_->setHeadCollision(c))
        refresh_();
}

void StyleSettingsDock::refresh_()
{
    widget()->setEnabled(session_->hasHead());
    if (!session_->hasHead())
        return;
    const hair::StyleDocument& doc = session_->document();
    loading_ = true;
    form_->setParams(doc.defaults.params);
    newWispLength_->setValue(doc.defaults.new_wisp_length);
    newWispControlPoints_->setValue(doc.defaults.new_wisp_control_points);
    styleSeed_->setSeed(doc.seed);
    keepOutside_->setChecked(doc.collision.enabled);
    headMargin_->setValue(doc.collision.margin);
    headMargin_->setEnabled(doc.collision.enabled);
    loading_ = false;
}

void StyleSettingsDock::refreshHead_()
{
    if (!session_->hasHead())
    {
        for (QLabel* l : {headFile_, headUnits_, headTriangles_, scalpArea_, symmetryPlane_})
            l->clear();
        return;
    }
    const hair::Head& head = session_->head();
    const QString path = QString::fromStdString(head.source_path());
    headFile_->setText(path.isEmpty() ? tr("(built in memory)") : QFileInfo(path).fileName());
    headFile_->setToolTip(path);
    headUnits_->setText(tr("%1 (%2 cm per unit)")
                            .arg(QString::fromStdString(head.units().name))
                            .arg(head.units().cm_per_unit));
    headTriangles_->setText(tr("%1 (%2 on the scalp)")
                                .arg(head.mesh().triangle_count())
                                .arg(head.scalp_triangles().size()));
    scalpArea_->setText(tr("%1 cm²").arg(head.scalp_area_cm2(), 0, 'f', 1));
    const hair::Plane& plane = session_->document().head.symmetry_plane;
    symmetryPlane_->setText(
        tr("through %1, normal %2").arg(formatVector(plane.point), formatVector(plane.normal)));
}
