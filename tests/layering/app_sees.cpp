// Positive control: the app's sources see the app's headers and Qt: the headers the wrong
// includes of the layers below name are there, so those fail for the layering alone.
#include <QString>
#include <QWidget>

#include "StyleSession.h"
