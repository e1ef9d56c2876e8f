#pragma once

#include <QString>
#include <QWidget>

#include "hair/style/style_document.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QFormLayout;
class QSpinBox;

//! Editors for one hair::DistributionParams, with the ranges hair::validate_params enforces and
//! the units as suffixes: density in strands/cm², length standard deviation in % of the key
//! strand's length, offsets in head units. Spin boxes commit on Enter, focus out or a step
//! (keyboard tracking off), so each committed value is one paramsEdited.
//! Only the field the user changed differs in the emitted params: values shown rounded to the
//! spin boxes' decimals never overwrite the stored ones.
//! Children are named after the fields ("density", "lengthSd", "maxOffset", "offsetGrowth",
//! "shapeVariation", "samplesPerSegment", "parameterization", "rootSampling").
//! A "Shape" group (object name "shapeGroup") holds the shape operators (issue 13), each with an
//! enable check box and its parameters in cm: "curlEnabled", "curlRadius", "curlPitch",
//! "curlSharedPhase"; "waveEnabled", "waveAmplitude", "waveWavelength", "waveSharedPhase";
//! "twistEnabled", "twistTurns" (turns per cm); "clumpEnabled", "clumpStrength" (%),
//! "clumpStart" (% of the key strand's length), "clumpExponent"; "frizzEnabled",
//! "frizzAmplitude", "frizzFrequency" (cycles per cm). A parameter's box is enabled with its
//! operator.
class DistributionParamsForm : public QWidget
{
    Q_OBJECT

public:
    explicit DistributionParamsForm(QWidget* parent = nullptr);

    //! Shows `params` (without emitting); their lengths are in cm on every head.
    void setParams(const hair::DistributionParams& params);
    const hair::DistributionParams& params() const { return params_; }
    //! The layout, so that owners can add rows of their own (seed, counts).
    QFormLayout* formLayout() const { return layout_; }

signals:
    void paramsEdited(const hair::DistributionParams& params);

private:
    QDoubleSpinBox* lengthBox_(const char* name, const QString& tip);
    //! A spin box for a shape parameter: range [lo, hi], `decimals`, `suffix`.
    QDoubleSpinBox* shapeBox_(const char* name, double lo, double hi, int decimals, double step,
                              const QString& suffix, const QString& tip);
    void buildShapeGroup_();
    void showShape_(const hair::ShapeOperators& s);
    void edited_(hair::DistributionParams changed);

    hair::DistributionParams params_;
    bool loading_{false};
    QFormLayout* layout_;
    QDoubleSpinBox* density_;
    QDoubleSpinBox* lengthSd_;
    QDoubleSpinBox* maxOffset_;
    QDoubleSpinBox* offsetGrowth_;
    QDoubleSpinBox* shapeVariation_;
    QSpinBox* samplesPerSegment_;
    QComboBox* parameterization_;
    QComboBox* rootSampling_;
    // Shape operators.
    QCheckBox* curlEnabled_;
    QDoubleSpinBox* curlRadius_;
    QDoubleSpinBox* curlPitch_;
    QCheckBox* curlShared_;
    QCheckBox* waveEnabled_;
    QDoubleSpinBox* waveAmplitude_;
    QDoubleSpinBox* waveWavelength_;
    QCheckBox* waveShared_;
    QCheckBox* twistEnabled_;
    QDoubleSpinBox* twistTurns_;
    QCheckBox* clumpEnabled_;
    QDoubleSpinBox* clumpStrength_;
    QDoubleSpinBox* clumpStart_;
    QDoubleSpinBox* clumpExponent_;
    QCheckBox* frizzEnabled_;
    QDoubleSpinBox* frizzAmplitude_;
    QDoubleSpinBox* frizzFrequency_;
};
