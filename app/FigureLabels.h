#pragma once

#include <QString>

class QLabel;
class QWidget;

// The labels in which the statistics dock and the comparison panel show their figures. A figure's
// label holds its text and, in its "value" property, the number the text shows (tests and
// scripts read it); a label without a figure holds an invalid "value".

//! `v` with `decimals` digits after the point, or "–" when it is not finite.
QString fixedNumber(double v, int decimals);
//! `v` with `precision` significant digits ('g' format), or "–" when it is not finite.
QString significantNumber(double v, int precision = 4);
//! A p-value with three decimals, "< 0.001" under 0.001, or "–" when it is not finite.
QString pValueText(double p);

//! A figure's label named `name` (its objectName): selectable, and wrapped, so that a narrow dock
//! (the window on a small screen) shows every figure whole on more lines instead of cutting it
//! at the right edge.
QLabel* valueLabel(QWidget* parent, const char* name);
//! Shows `text` in `label`, the figure `value` in its "value" property.
void setNumber(QLabel* label, double value, const QString& text);
//! Shows `text` in `label` with no figure (an invalid "value").
void setNoNumber(QLabel* label, const QString& text);
//! Empties `label`: no text, no figure.
void clearNumber(QLabel* label);
