#pragma once

#include <QDockWidget>

#include "vtkHairStrandShading.h"

class QComboBox;
class QDoubleSpinBox;
class QPushButton;

//! How the generated hair is drawn (View > Hair Shading > Settings...): the mode (lit as hair, or
//! flat lines in each wisp's colour), the hair colour at the root and at the tip, and the two
//! specular highlights (strength, shift along the strand in degrees, exponent). Every change is
//! emitted at once (the view redraws) and kept in the settings (saveSettings) by the window.
//! Children: "shadingMode", "rootColour", "tipColour", "primaryStrength", "primaryShift",
//! "primaryExponent", "secondaryStrength", "secondaryShift", "secondaryExponent",
//! "shadingDefaults".
class HairShadingDock : public QDockWidget
{
    Q_OBJECT

public:
    explicit HairShadingDock(QWidget* parent = nullptr);

    hairvtk::HairShadingSettings settings() const { return settings_; }
    //! Shows `settings` (Clamped) in the controls without emitting settingsChanged.
    void setSettings(const hairvtk::HairShadingSettings& settings);
    //! As a user's edit: shows `settings` and emits settingsChanged when they differ.
    void applySettings(const hairvtk::HairShadingSettings& settings);

    //! The settings kept under "view/hairShading/" in QSettings; the defaults
    //! (hairvtk::HairShadingSettings{}: lit) for what is missing or not understood.
    static hairvtk::HairShadingSettings loadSettings();
    static void saveSettings(const hairvtk::HairShadingSettings& settings);

signals:
    void settingsChanged(const hairvtk::HairShadingSettings& settings);

private:
    void showSettings_();
    void edited_();
    void chooseColour_(bool root);

    hairvtk::HairShadingSettings settings_;
    QComboBox* mode_;
    QPushButton* rootColour_;
    QPushButton* tipColour_;
    QDoubleSpinBox* primaryStrength_;
    QDoubleSpinBox* primaryShift_;
    QDoubleSpinBox* primaryExponent_;
    QDoubleSpinBox* secondaryStrength_;
    QDoubleSpinBox* secondaryShift_;
    QDoubleSpinBox* secondaryExponent_;
    bool loading_{false};
};
