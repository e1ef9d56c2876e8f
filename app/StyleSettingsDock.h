#pragma once

#include <QDockWidget>

#include "hair/style/style_document.h"

class DistributionParamsForm;
class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QSpinBox;
class SeedEdit;
class StyleSession;

//! The style's global settings: the defaults new wisps get (parameters, key strand length and
//! control point count), the style seed (changing it changes every wisp's strands), and the
//! head's facts, read-only (file, units, triangles, scalp area, symmetry plane).
//! Each committed change is one undo step through StyleSession::setDefaults / setStyleSeed.
//! Children: "newWispLength", "newWispControlPoints", "styleSeed", "headFile", "headUnits",
//! "headTriangles", "scalpArea", "symmetryPlane", and the form's field names.
class StyleSettingsDock : public QDockWidget
{
    Q_OBJECT

public:
    explicit StyleSettingsDock(StyleSession* session, QWidget* parent = nullptr);

private:
    void refresh_();
    void refreshHead_();
    void editDefaults_(const hair::StyleDefaults& defaults);
    void editCollision_();

    StyleSession* session_;
    DistributionParamsForm* form_;
    QDoubleSpinBox* newWispLength_;
    QSpinBox* newWispControlPoints_;
    SeedEdit* styleSeed_;
    QCheckBox* keepOutside_;
    QDoubleSpinBox* headMargin_;
    QLabel* headFile_;
    QLabel* headUnits_;
    QLabel* headTriangles_;
    QLabel* scalpArea_;
    QLabel* symmetryPlane_;
    bool loading_{false};
};
