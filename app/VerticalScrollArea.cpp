#include "VerticalScrollArea.h"

#include <QScrollArea>

QScrollArea* verticalScrollArea(QWidget* parent, QWidget* content)
{
    auto* scroll = new QScrollArea(parent);
    scroll->setFrameShape(QFrame::NoFrame);
    scroll->setWidgetResizable(true);
    scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    if (content)
        scroll->setWidget(content);
    return scroll;
}
