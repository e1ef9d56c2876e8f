#include "SeedEdit.h"

#include <QRegularExpressionValidator>

SeedEdit::SeedEdit(QWidget* parent) : QLineEdit(parent)
{
    // Up to 20 digits; values above 2^64 - 1 are refused in commit_.
    setValidator(
        new QRegularExpressionValidator(QRegularExpression(QStringLiteral("[0-9]{1,20}")), this));
    setToolTip(tr("Any whole number from 0 to 18446744073709551615"));
    setSeed(0);
    connect(this, &QLineEdit::editingFinished, this, &SeedEdit::commit_);
}

void SeedEdit::setSeed(std::uint64_t seed)
{
    seed_ = seed;
    setText(QString::number(seed));
}

void SeedEdit::commit_()
{
    bool ok = false;
    const qulonglong value = text().toULongLong(&ok);
    if (!ok)
    {
        setSeed(seed_); // out of range or empty: back to the value in force
        return;
    }
    if (value == seed_)
        return;
    seed_ = value;
    emit seedEdited(seed_);
}
