#include "HairShadingDock.h"

#include <QColor>
#include <QColorDialog>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QPushButton>
#include <QSettings>
#include <QVBoxLayout>

#include <cmath>

namespace {

using Settings = hairvtk::HairShadingSettings;

QColor toQColor(const std::array<float, 3>& c)
{
    return QColor::fromRgbF(static_cast<double>(c[0]), static_cast<double>(c[1]),
                            static_cast<double>(c[2]));
}

std::array<float, 3> fromQColor(const QColor& c)
{
    return {static_cast<float>(c.redF()), static_cast<float>(c.greenF()),
            static_cast<float>(c.blueF())};
}

void showColour(QPushButton* button, const std::array<float, 3>& c)
{
    const QColor q = toQColor(c);
    button->setText(q.name());
    // Text readable on the swatch.
    const QString text = q.lightnessF() > 0.55 ? QStringLiteral("black") : QStringLiteral("white");
    button->setStyleSheet(
        QStringLiteral("QPushButton { background-color: %1; color: %2; }").arg(q.name(), text));
}

QDoubleSpinBox* spin(const char* name, double lo, double hi, double step, int decimals,
                     const QString& suffix, const QString& tip, QWidget* parent)
{
    auto* s = new QDoubleSpinBox(parent);
    s->setObjectName(QString::fromLatin1(name));
    s->setRange(lo, hi);
    s->setSingleStep(step);
    s->setDecimals(decimals);
    s->setSuffix(suffix);
    s->setToolTip(tip);
    s->setKeyboardTracking(false);
    return s;
}

const QString group = QStringLiteral("view/hairShading/");

float readFloat(const QSettings& q, const QString& key, float fallback)
{
    bool ok = false;
    const float v = q.value(group + key).toFloat(&ok);
    return ok && std::isfinite(v) ? v : fallback;
}

std::array<float, 3> readColour(const QSettings& q, const QString& key,
                                const std::array<float, 3>& fallback)
{
    const QColor c(q.value(group + key).toString());
    return c.isValid() ? fromQColor(c) : fallback;
}

} // namespace

HairShadingDock::HairShadingDock(QWidget* parent) : QDockWidget(tr("Hair Shading"), parent)
{
    setObjectName(QStringLiteral("HairShadingDock"));
    auto* body = new QWidget(this);
    auto* layout = new QVBoxLayout(body);

    auto* look = new QGroupBox(tr("Hair"), body);
    auto* lookLayout = new QFormLayout(look);
    mode_ = new QComboBox(look);
    mode_->setObjectName(QStringLiteral("shadingMode"));
    mode_->addItem(tr("Lit as hair"));
    mode_->addItem(tr("Per-wisp colours (flat)"));
    mode_->setToolTip(tr("Lit: highlights along the strands, the root-to-tip colour, darker "
                         "roots and depth. Per-wisp colours: flat lines in each wisp's colour."));
    rootColour_ = new QPushButton(look);
    rootColour_->setObjectName(QStringLiteral("rootColour"));
    rootColour_->setToolTip(tr("Hair colour at the roots (lit)"));
    tipColour_ = new QPushButton(look);
    tipColour_->setObjectName(QStringLiteral("tipColour"));
    tipColour_->setToolTip(tr("Hair colour at the tips (lit)"));
    lookLayout->addRow(tr("Shading"), mode_);
    lookLayout->addRow(tr("Root colour"), rootColour_);
    lookLayout->addRow(tr("Tip colour"), tipColour_);
    layout->addWidget(look);

    const QString strengthTip = tr("Brightness of the highlight (0 turns it off)");
    const QString shiftTip = tr("Moves the highlight along the strands: positive towards the "
                                "tips, negative towards the roots");
    const QString exponentTip = tr("Larger is a narrower, sharper highlight");
    const QString degrees = QStringLiteral("\xC2\xB0");
    auto lobeBox = [&](const QString& title, const char* prefix, QDoubleSpinBox*& strength,
                       QDoubleSpinBox*& shift, QDoubleSpinBox*& exponent) {
        auto* box = new QGroupBox(title, body);
        auto* form = new QFormLayout(box);
        const QString p = QString::fromLatin1(prefix);
        strength = spin((p + "Strength").toLatin1().constData(), 0.0, Settings::maxStrength, 0.05,
                        2, QString(), strengthTip, box);
        shift = spin((p + "Shift").toLatin1().constData(), -Settings::maxShiftDegrees,
                     Settings::maxShiftDegrees, 1.0, 1, degrees, shiftTip, box);
        exponent = spin((p + "Exponent").toLatin1().constData(), Settings::minExponent,
                        Settings::maxExponent, 5.0, 0, QString(), exponentTip, box);
        form->addRow(tr("Strength"), strength);
        form->addRow(tr("Shift"), shift);
        form->addRow(tr("Exponent"), exponent);
        layout->addWidget(box);
    };
    lobeBox(tr("Primary highlight (white)"), "primary", primaryStrength_, primaryShift_,
            primaryExponent_);
    lobeBox(tr("Secondary highlight (hair colour)"), "secondary", secondaryStrength_,
            secondaryShift_, secondaryExponent_);
    auto* defaults = new QPushButton(tr("Defaults"), body);
    defaults->setObjectName(QStringLiteral("shadingDefaults"));
    defaults->setToolTip(tr("The default colours and highlights (keeps the shading mode)"));
    layout->addWidget(defaults);
    layout->addStretch(1);
    setWidget(body);

    connect(mode_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] { edited_(); });
    for (QDoubleSpinBox* s : {primaryStrength_, primaryShift_, primaryExponent_, secondaryStrength_,
                              secondaryShift_, secondaryExponent_})
        connect(s, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] { edited_(); });
    connect(rootColour_, &QPushButton::clicked, this, [this] { chooseColour_(true); });
    connect(tipColour_, &QPushButton::clicked, this, [this] { chooseColour_(false); });
    connect(defaults, &QPushButton::clicked, this, [this] {
        Settings s;
        s.mode = settings_.mode;
        applySettings(s);
    });
    showSettings_();
}

void HairShadingDock::setSettings(const hairvtk::HairShadingSettings& settings)
{
    settings_ = settings.Clamped();
    showSettings_();
}

void HairShadingDock::applySettings(const hairvtk::HairShadingSettings& settings)
{
    const Settings s = settings.Clamped();
    if (s == settings_)
        return;
    setSettings(s);
    emit settingsChanged(settings_);
}

void HairShadingDock::showSettings_()
{
    loading_ = true;
    mode_->setCurrentIndex(settings_.mode == Settings::Mode::Lit ? 0 : 1);
    showColour(rootColour_, settings_.rootColour);
    showColour(tipColour_, settings_.tipColour);
    primaryStrength_->setValue(static_cast<double>(settings_.primary.strength));
    primaryShift_->setValue(static_cast<double>(settings_.primary.shiftDegrees));
    primaryExponent_->setValue(static_cast<double>(settings_.primary.exponent));
    secondaryStrength_->setValue(static_cast<double>(settings_.secondary.strength));
    secondaryShift_->setValue(static_cast<double>(settings_.secondary.shiftDegrees));
    secondaryExponent_->setValue(static_cast<double>(settings_.secondary.exponent));
    const bool lit = settings_.mode == Settings::Mode::Lit;
    for (QWidget* w : std::initializer_list<QWidget*>{
             rootColour_, tipColour_, primaryStrength_, primaryShift_, primaryExponent_,
             secondaryStrength_, secondaryShift_, secondaryExponent_})
        w->setEnabled(lit);
    loading_ = false;
}

void HairShadingDock::edited_()
{
    if (loading_)
        return;
    Settings s = settings_;
    s.mode = mode_->currentIndex() == 0 ? Settings::Mode::Lit : Settings::Mode::PerWispColour;
    s.primary = {static_cast<float>(primaryStrength_->value()),
                 static_cast<float>(primaryShift_->value()),
                 static_cast<float>(primaryExponent_->value())};
    s.secondary = {static_cast<float>(secondaryStrength_->value()),
                   static_cast<float>(secondaryShift_->value()),
                   static_cast<float>(secondaryExponent_->value())};
    applySettings(s);
}

void HairShadingDock::chooseColour_(bool root)
{
    const std::array<float, 3>& now = root ? settings_.rootColour : settings_.tipColour;
    const QColor c = QColorDialog::getColor(
        toQColor(now), this, root ? tr("Hair Colour at the Roots") : tr("Hair Colour at the Tips"));
    if (!c.isValid())
        return;
    Settings s = settings_;
    (root ? s.rootColour : s.tipColour) = fromQColor(c);
    applySettings(s);
}

hairvtk::HairShadingSettings HairShadingDock::loadSettings()
{
    const QSettings q;
    const Settings d;
    Settings s;
    s.mode = q.value(group + "mode").toString() == QLatin1String("flat")
                 ? Settings::Mode::PerWispColour
                 : Settings::Mode::Lit;
    s.rootColour = readColour(q, "rootColour", d.rootColour);
    s.tipColour = readColour(q, "tipColour", d.tipColour);
    s.primary = {readFloat(q, "primaryStrength", d.primary.strength),
                 readFloat(q, "primaryShift", d.primary.shiftDegrees),
                 readFloat(q, "primaryExponent", d.primary.exponent)};
    s.secondary = {readFloat(q, "secondaryStrength", d.secondary.strength),
                   readFloat(q, "secondaryShift", d.secondary.shiftDegrees),
                   readFloat(q, "secondaryExponent", d.secondary.exponent)};
    return s.Clamped();
}

void HairShadingDock::saveSettings(const hairvtk::HairShadingSettings& settings)
{
    QSettings q;
    const Settings s = settings.Clamped();
    q.setValue(group + "mode", s.mode == Settings::Mode::Lit ? "lit" : "flat");
    q.setValue(group + "rootColour", toQColor(s.rootColour).name());
    q.setValue(group + "tipColour", toQColor(s.tipColour).name());
    q.setValue(group + "primaryStrength", static_cast<double>(s.primary.strength));
    q.setValue(group + "primaryShift", static_cast<double>(s.primary.shiftDegrees));
    q.setValue(group + "primaryExponent", static_cast<double>(s.primary.exponent));
    q.setValue(group + "secondaryStrength", static_cast<double>(s.secondary.strength));
    q.setValue(group + "secondaryShift", static_cast<double>(s.secondary.shiftDegrees));
    q.setValue(group + "secondaryExponent", static_cast<double>(s.secondary.exponent));
}
