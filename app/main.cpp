// hairstudio: the interactive hair styling application.
//   hairstudio [STYLE.json] [--head FILE [--units U] [--scale S]]
// With no arguments it opens the smooth demo style on the built-in default head.

#include <QApplication>
#include <QElapsedTimer>
#include <QTimer>
#include <QCommandLineParser>
#include <QMessageBox>
#include <QSurfaceFormat>
#include <QVTKOpenGLNativeWidget.h>

#include <cstdio>

#include "HairView.h"
#include "MainWindow.h"
#include "StyleSession.h"
#include "libhair/units.h"

int main(int argc, char** argv)
{
    // Before the QApplication exists, or VTK gets no usable OpenGL context.
    QElapsedTimer startup;
    startup.start();
    QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
    QApplication app(argc, argv);
    QApplication::setApplicationName("Hair Studio");
    QApplication::setOrganizationName("Hair Studio");
    QApplication::setApplicationVersion(HAIR_VERSION);

    QCommandLineParser parser;
    parser.setApplicationDescription("Interactive styling of virtual hair.");
    parser.addHelpOption();
    parser.addVersionOption();
    parser.addPositionalArgument("style", "Style document (JSON) to open.", "[STYLE.json]");
    QCommandLineOption headOption("head", "Head mesh (OBJ, PLY, STL, OFF) to open.", "FILE");
    QCommandLineOption unitsOption("units", "Units of --head: mm, cm, dm, m or unitless.", "UNIT", "cm");
    QCommandLineOption scaleOption("scale", "Centimetres per unit for --units unitless.", "S", "1");
    QCommandLineOption screenshotOption(
        "screenshot", "Save a picture of the window once it is drawn, then quit (for docs and checks).",
        "FILE.png");
    parser.addOptions({headOption, unitsOption, scaleOption, screenshotOption});
    parser.process(app);

    StyleSession session;
    try
    {
        const QStringList args = parser.positionalArguments();
        if (!args.isEmpty())
            session.openStyle(args.first(), parser.value(headOption));
        else if (parser.isSet(headOption))
            session.importHead(parser.value(headOption),
                               hair::make_length_unit(parser.value(unitsOption).toStdString(),
                                                      parser.value(scaleOption).toDouble()));
        else
            session.openStyle(StyleSession::defaultStylePath());
    }
    catch (const std::exception& e)
    {
        // Start on the default head so the user can still work, and say what went wrong.
        session.newStyle(StyleSession::loadDefaultHead());
        QMessageBox::warning(nullptr, "Hair Studio", QString::fromUtf8(e.what()));
    }

    MainWindow window(&session);
    window.show();
    if (parser.isSet(screenshotOption))
    {
        const QString path = parser.value(screenshotOption);
        QTimer::singleShot(0, &window, [&window, path, &startup] {
            window.view()->render();
            const bool ok = window.grab().save(path);
            std::fprintf(stderr, "hairstudio: %s %s after %.0f ms\n", ok ? "saved" : "could not save",
                         path.toLocal8Bit().constData(), static_cast<double>(startup.nsecsElapsed()) / 1e6);
            QApplication::exit(ok ? 0 : 1);
        });
    }
    return app.exec();
}
