#pragma once

class QScrollArea;
class QWidget;

//! A frameless scroll area for a column of controls or figures taller than a small screen: it
//! scrolls only vertically, its content as wide as the area (resized with it, no horizontal
//! scroll bar). `content`, when given, becomes its widget.
QScrollArea* verticalScrollArea(QWidget* parent, QWidget* content = nullptr);
