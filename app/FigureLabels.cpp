#include "FigureLabels.h"

#include <cmath>

#include <QLabel>
#include <QVariant>

QString fixedNumber(double v, int decimals)
{
    return std::isfinite(v) ? QString::number(v, 'f', decimals) : QStringLiteral("–");
}

QString significantNumber(double v, int precision)
{
    return std::isfinite(v) ? QString::number(v, 'g', precision) : QStringLiteral("–");
}

QString pValueText(double p)
{
    if (!std::isfinite(p))
        return QStringLiteral("–");
    return p < 0.001 ? QStringLiteral("< 0.001") : QString::number(p, 'f', 3);
}

QLabel* valueLabel(QWidget* parent, const char* name)
{
    auto* l = new QLabel(parent);
    l->setObjectName(QString::fromLatin1(name));
    l->setTextInteractionFlags(Qt::TextSelectableByMouse);
    l->setWordWrap(true);
    return l;
}

void setNumber(QLabel* label, double value, const QString& text)
{
    label->setProperty("value", value);
    label->setText(text);
}

void setNoNumber(QLabel* label, const QString& text)
{
    label->setProperty("value", QVariant());
    label->setText(text);
}

void clearNumber(QLabel* label)
{
    label->setProperty("value", QVariant());
    label->clear();
}
