#pragma once

#include <QDialog>
#include <QPointer>

#include "ReferenceHair.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;

//! File > Align Reference Hair... (shown after an import): the unit the reference file's
//! coordinates are in (the file's own where the format has one, USD's metersPerUnit; else as
//! declared: mm, cm, dm, m, or "head units" for none) and the similarity transform that places it
//! on the head (uniform scale, rotation as angles in degrees about x, then y, then z, translation
//! in head units). Every change applies at once (ReferenceHair::setAlignment): the view follows.
//! Cancel puts back the alignment the dialog opened with. Modeless.
class ReferenceAlignDialog : public QDialog
{
    Q_OBJECT

public:
    explicit ReferenceAlignDialog(ReferenceHair* reference, QWidget* parent = nullptr);

    //! The alignment the fields describe.
    ReferenceHair::Alignment alignment() const;
    //! Puts `a` in the fields (and so applies it).
    void setAlignment(const ReferenceHair::Alignment& a);
    //! Reads the reference's alignment into the fields (it was changed elsewhere, or another
    //! reference was loaded).
    void reload();

    //! The rotation of angles (degrees) about x, then y, then z: glm's Euler quaternion.
    static glm::dquat rotationOfAngles(double xDegrees, double yDegrees, double zDegrees);

public slots:
    //! Cancel: the alignment the dialog opened with, then closes.
    void reject() override;

private:
    void apply_();

    QPointer<ReferenceHair> reference_;
    ReferenceHair::Alignment opened_;
    bool loading_{false};
    QLabel* file_;
    QComboBox* units_;
    QDoubleSpinBox* scale_;
    QDoubleSpinBox* angles_[3];
    QDoubleSpinBox* translation_[3];
    QLabel* status_;
};
