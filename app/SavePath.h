#pragma once

#include <QString>

class QWidget;

//! `path` ending in ".`extension`" (case-insensitive): as it is when it does, else with it added
//! ("style" -> "style.json", "Style.JSON" stays).
QString withExtension(const QString& path, const QString& extension);

//! Asks where to save (QFileDialog::getSaveFileName with `title`, the start path `start` and the
//! name filter `filter`) and gives the chosen path withExtension `extension`; empty when the user
//! cancels. Every "Save..." and "Export..." of the application asks through it.
QString askSavePath(QWidget* parent, const QString& title, const QString& start,
                    const QString& filter, const QString& extension);
