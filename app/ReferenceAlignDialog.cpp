#include "ReferenceAlignDialog.h"

#include <cmath>
#include <exception>

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QVBoxLayout>

#include <glm/gtc/quaternion.hpp>

#include "hair/base/units.h"

namespace {

QDoubleSpinBox* spin(QWidget* parent, const QString& name, double lo, double hi, int decimals,
                     double step)
{
    auto* s = new QDoubleSpinBox(parent);
    s->setObjectName(name);
    s->setRange(lo, hi);
    s->setDecimals(decimals);
    s->setSingleStep(step);
    s->setKeyboardTracking(false);
    return s;
}

const char* const kUnitNames[] = {"mm", "cm", "dm", "m"};

} // namespace

glm::dquat ReferenceAlignDialog::rotationOfAngles(double xDegrees, double yDegrees, double zDegrees)
{
    return glm::dquat(glm::radians(glm::dvec3(xDegrees, yDegrees, zDegrees)));
}

ReferenceAlignDialog::ReferenceAlignDialog(ReferenceHair* reference, QWidget* parent)
    : QDialog(parent), reference_(reference)
{
    setObjectName(QStringLiteral("referenceAlignment"));
    setWindowTitle(tr("Align Reference Hair"));
    setModal(false);
    auto* layout = new QVBoxLayout(this);
    file_ = new QLabel(this);
    file_->setObjectName(QStringLiteral("referenceFile"));
    file_->setWordWrap(true);
    layout->addWidget(file_);
    auto* form = new QFormLayout;
    units_ = new QComboBox(this);
    units_->setObjectName(QStringLiteral("referenceUnits"));
    units_->addItem(QString()); // the file's own: its text is set by reload()
    for (const char* u : kUnitNames)
        units_->addItem(QString::fromLatin1(u), QString::fromLatin1(u));
    units_->setToolTip(tr("The unit of the file's coordinates; they are converted to the head's"));
    form->addRow(tr("File unit"), units_);
    scale_ = spin(this, QStringLiteral("referenceScale"), 1e-4, 1e4, 4, 0.01);
    form->addRow(tr("Scale"), scale_);
    const char* axes[3] = {"X", "Y", "Z"};
    auto* rotation = new QHBoxLayout;
    auto* translation = new QHBoxLayout;
    for (int i = 0; i < 3; ++i)
    {
        angles_[i] =
            spin(this, QStringLiteral("referenceAngle%1").arg(axes[i]), -360.0, 360.0, 2, 5.0);
        angles_[i]->setPrefix(QString::fromLatin1(axes[i]) + " ");
        angles_[i]->setSuffix(QStringLiteral("°"));
        rotation->addWidget(angles_[i]);
        translation_[i] =
            spin(this, QStringLiteral("referenceTranslation%1").arg(axes[i]), -1e5, 1e5, 3, 0.1);
        translation_[i]->setPrefix(QString::fromLatin1(axes[i]) + " ");
        translation->addWidget(translation_[i]);
    }
    form->addRow(tr("Rotation (x, then y, then z)"), rotation);
    form->addRow(tr("Translation (head units)"), translation);
    layout->addLayout(form);
    status_ = new QLabel(this);
    status_->setObjectName(QStringLiteral("alignmentStatus"));
    status_->setWordWrap(true);
    layout->addWidget(status_);
    auto* buttons = new QDialogButtonBox(
        QDialogButtonBox::Close | QDialogButtonBox::Cancel | QDialogButtonBox::Reset, this);
    connect(buttons->button(QDialogButtonBox::Close), &QPushButton::clicked, this,
            &QDialog::accept);
    connect(buttons->button(QDialogButtonBox::Cancel), &QPushButton::clicked, this,
            &QDialog::reject);
    connect(buttons->button(QDialogButtonBox::Reset), &QPushButton::clicked, this,
            [this] { setAlignment({}); });
    layout->addWidget(buttons);

    connect(units_, qOverload<int>(&QComboBox::currentIndexChanged), this,
            [this](int) { apply_(); });
    for (QDoubleSpinBox* s : {scale_, angles_[0], angles_[1], angles_[2], translation_[0],
                              translation_[1], translation_[2]})
        connect(s, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
                [this](double) { apply_(); });
    reload();
}

void ReferenceAlignDialog::reload()
{
    if (!reference_ || !reference_->isLoaded())
        return;
    opened_ = reference_->alignment();
    const std::optional<hair::LengthUnit>& own = reference_->raw().units;
    file_->setText(
        tr("%1 (%2): %3 strands")
            .arg(QFileInfo(reference_->path()).fileName(),
                 QString::fromLatin1(hair::hair_file_format_name(reference_->raw().format)))
            .arg(reference_->raw().strands.strand_count()));
    units_->setItemText(0, own ? tr("the file's own (%1)").arg(QString::fromStdString(own->name))
                               : tr("none: head units"));
    setAlignment(opened_);
}

void ReferenceAlignDialog::setAlignment(const ReferenceHair::Alignment& a)
{
    loading_ = true;
    int unit = 0;
    if (a.declaredUnits)
        for (int i = 1; i < units_->count(); ++i)
            if (units_->itemData(i).toString().toStdString() == a.declaredUnits->name)
                unit = i;
    units_->setCurrentIndex(unit);
    scale_->setValue(a.transform.scale);
    const glm::dvec3 angles = glm::degrees(glm::eulerAngles(a.transform.rotation));
    for (int i = 0; i < 3; ++i)
    {
        angles_[i]->setValue(angles[i]);
        translation_[i]->setValue(a.transform.translation[i]);
    }
    loading_ = false;
    // The fields round; the reference keeps the exact alignment it was given.
    if (reference_ && reference_->isLoaded())
    {
        try
        {
            reference_->setAlignment(a);
            status_->clear();
        }
        catch (const std::exception& e)
        {
            status_->setText(QString::fromUtf8(e.what()));
        }
    }
}

ReferenceHair::Alignment ReferenceAlignDialog::alignment() const
{
    ReferenceHair::Alignment a;
    if (units_->currentIndex() > 0)
        a.declaredUnits = hair::make_length_unit(units_->currentData().toString().toStdString());
    a.transform.scale = scale_->value();
    a.transform.rotation =
        rotationOfAngles(angles_[0]->value(), angles_[1]->value(), angles_[2]->value());
    a.transform.translation =
        glm::dvec3(translation_[0]->value(), translation_[1]->value(), translation_[2]->value());
    // Zero angles give exactly no rotation, so that an untouched transform stays the identity.
    if (angles_[0]->value() == 0.0 && angles_[1]->value() == 0.0 && angles_[2]->value() == 0.0)
        a.transform.rotation = glm::dquat(1.0, 0.0, 0.0, 0.0);
    return a;
}

void ReferenceAlignDialog::apply_()
{
    if (loading_ || !reference_ || !reference_->isLoaded())
        return;
    try
    {
        reference_->setAlignment(alignment());
        status_->clear();
    }
    catch (const std::exception& e)
    {
        status_->setText(QString::fromUtf8(e.what()));
    }
}

void ReferenceAlignDialog::reject()
{
    setAlignment(opened_);
    QDialog::reject();
}
