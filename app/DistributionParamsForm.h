#pragma once

#include <QString>
#include <QWidget>

#include "hair/style/style_document.h"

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
};
