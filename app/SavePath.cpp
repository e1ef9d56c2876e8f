#include "SavePath.h"

#include <QFileDialog>

QString withExtension(const QString& path, const QString& extension)
{
    const QString suffix = QStringLiteral(".") + extension;
    return path.endsWith(suffix, Qt::CaseInsensitive) ? path : path + suffix;
}

QString askSavePath(QWidget* parent, const QString& title, const QString& start,
                    const QString& filter, const QString& extension)
{
    const QString path = QFileDialog::getSaveFileName(parent, title, start, filter);
    return path.isEmpty() ? QString() : withExtension(path, extension);
}
