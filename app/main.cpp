// hairstudio: the interactive hair styling application.
//   hairstudio [STYLE.json] [--head FILE [--units U] [--scale S]] (hairstudio --help for the rest)
// With no arguments it opens the smooth demo style on the built-in default head.

#include <QApplication>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QStatusBar>
#include <QTimer>
#include <QCommandLineParser>
#include <QMessageBox>
#include <QRegularExpression>
#include <QSurfaceFormat>
#include <QVTKOpenGLNativeWidget.h>
#include <vtkRenderWindow.h>

#include <cstdio>
#include <ctime>
#include <map>
#include <optional>

#include <QAction>

#include "ComparisonPanel.h"
#include "HairView.h"
#include "MainWindow.h"
#include "StatisticsDock.h"
#include "StatisticsModel.h"
#include "StyleSession.h"
#include "ViewRefresh.h"
#include "ReferenceHair.h"
#include "hair/base/units.h"
#include "hair/generation/wisp_generator.h"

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
    QCommandLineOption unitsOption("units", "Units of --head: mm, cm, dm, m or unitless.", "UNIT",
                                   "cm");
    QCommandLineOption scaleOption("scale", "Centimetres per unit for --units unitless.", "S", "1");
    QCommandLineOption screenshotOption(
        "screenshot",
        "Save a picture of the window once it is drawn, then quit (for docs and checks).",
        "FILE.png");
    QCommandLineOption selectWispOption("select-wisp", "Select the wisp with this id at start.",
                                        "ID");
    QCommandLineOption selectPointOption("select-point",
                                         "With --select-wisp: select this control point.", "INDEX");
    QCommandLineOption viewOption("view", "Start with this camera view: front, side, top or back.",
                                  "VIEW");
    QCommandLineOption frameOption(
        "frame-selected",
        "Frame what --select-wisp/--select-point selected (View > Frame Selected).");
    QCommandLineOption statisticsOption(
        "show-statistics", "Show the Statistics dock for the selected wisp or the whole style.",
        "wisp|style|reference|comparison");
    QCommandLineOption importHairOption(
        "import-hair",
        "Reference hair to draw over the head and compare with (File > Import Reference "
        "Hair...): .hair, .data, .tfx, .obj or .usda.",
        "FILE");
    QCommandLineOption hairUnitsOption(
        "hair-units",
        "The --import-hair file's unit (mm, cm, dm, m) when its format has none; "
        "converted to the head's.",
        "UNIT");
    QCommandLineOption hairTransformOption(
        "hair-transform",
        "Align --import-hair with the head: 'scale qw qx qy qz tx ty tz' (8 numbers, "
        "a unit quaternion, translation in head units: the coordinates of the head mesh, cm "
        "on a cm head), after the conversion to the head's unit, as hairgen compare "
        "--reference-transform.",
        "NUMBERS");
    QCommandLineOption densityOption(
        "density-map", "Colour the scalp by root density (View > Colour Scalp by Root Density).");
    QCommandLineOption hideOption("hide",
                                  "Start with these layers hidden, comma-separated: hair, keys "
                                  "(View > Show Hair, Show Key Strands).",
                                  "LAYERS");
    QCommandLineOption shadingOption(
        "shading",
        "Draw the hair lit as hair (lit) or in flat per-wisp colours (flat), this run only "
        "(View > Hair Shading sets it for good).",
        "lit|flat");
    QCommandLineOption fullDetailOption(
        "full-detail", "Draw every strand from the start, on software OpenGL too (View > Preview "
                       "off; without it such a machine starts in preview).");
    QCommandLineOption budgetOption(
        "memory-budget",
        "Refuse generations estimated to need more memory than SIZE (512M, 4G, ...; this run only, "
        "File > Generation Memory Budget sets it for good).",
        "SIZE");
    parser.addOptions({headOption, unitsOption, scaleOption, screenshotOption, selectWispOption,
                       selectPointOption, viewOption, frameOption, statisticsOption, densityOption,
                       hideOption, shadingOption, fullDetailOption, budgetOption, importHairOption,
                       hairUnitsOption, hairTransformOption});
    parser.process(app);

    // The demo style opens here, before the window (it takes a few tens of milliseconds). A style
    // named on the command line may be dense: the window opens it once shown, on a worker thread
    // with a progress dialog that can cancel (the default head stays then).
    StyleSession session;
    session.setMemoryBudget(MainWindow::savedMemoryBudget());
    if (parser.isSet(budgetOption))
    {
        const auto budget = hair::parse_byte_size(parser.value(budgetOption).toStdString());
        if (!budget)
        {
            std::fprintf(stderr,
                         "hairstudio: --memory-budget %s: not a size such as 512M, 4G or "
                         "1000000 (bytes)\n",
                         parser.value(budgetOption).toLocal8Bit().constData());
            return 2;
        }
        session.setMemoryBudget(*budget);
    }
    const QStringList args = parser.positionalArguments();
    // A head or a style asked for on the command line that is not there is never replaced by the
    // built-in ones: say which file, and stop (a script sees the exit code).
    const auto requireFile = [](const QString& what, const QString& path) {
        const QFileInfo info(path);
        const char* problem = !info.exists()       ? "no such file"
                              : !info.isFile()     ? "not a file"
                              : !info.isReadable() ? "not readable"
                                                   : nullptr;
        if (problem)
            std::fprintf(stderr, "hairstudio: %s %s: %s\n", what.toLocal8Bit().constData(),
                         QFileInfo(path).absoluteFilePath().toLocal8Bit().constData(), problem);
        return problem == nullptr;
    };
    if (parser.isSet(headOption) && !requireFile("--head", parser.value(headOption)))
        return 2;
    if (!args.isEmpty() && !requireFile("style", args.first()))
        return 2;
    try
    {
        if (!args.isEmpty())
            session.newStyle(StyleSession::loadDefaultHead());
        else if (parser.isSet(headOption))
            session.importHead(parser.value(headOption),
                               hair::make_length_unit(parser.value(unitsOption).toStdString(),
                                                      parser.value(scaleOption).toDouble()));
        else
            session.openStyle(StyleSession::defaultStylePath());
    }
    catch (const std::exception& e)
    {
        if (args.isEmpty() && parser.isSet(headOption))
        {
            // The head asked for cannot be used: no window on another head.
            std::fprintf(stderr, "hairstudio: --head %s: %s\n",
                         parser.value(headOption).toLocal8Bit().constData(), e.what());
            return 1;
        }
        // Start on the default head so the user can still work, and say what went wrong.
        session.newStyle(StyleSession::loadDefaultHead());
        QMessageBox::warning(nullptr, "Hair Studio", QString::fromUtf8(e.what()));
    }

    std::optional<hairvtk::HairShadingSettings::Mode> shadingMode;
    if (parser.isSet(shadingOption))
    {
        const QString mode = parser.value(shadingOption).toLower();
        if (mode != "lit" && mode != "flat")
        {
            std::fprintf(stderr, "hairstudio: --shading %s: expected lit or flat\n",
                         parser.value(shadingOption).toLocal8Bit().constData());
            return 2;
        }
        shadingMode = mode == "lit" ? hairvtk::HairShadingSettings::Mode::Lit
                                    : hairvtk::HairShadingSettings::Mode::PerWispColour;
    }

    MainWindow window(&session);
    if (shadingMode)
    {
        hairvtk::HairShadingSettings shading = window.view()->hairShading();
        shading.mode = *shadingMode;
        window.setHairShading(shading, false);
    }
    // Software OpenGL (Mesa llvmpipe, e.g. under Xvfb or in a VM) draws about a million points a
    // second: start in preview so that the window comes up at once; View > Preview shows all.
    if (!parser.isSet(fullDetailOption) && HairView::isSoftwareOpenGL())
    {
        window.action("actionPreview")->setChecked(true);
        window.statusBar()->showMessage(
            QObject::tr(
                "Software OpenGL detected: drawing a preview of the strands (View > Preview "
                "draws them all)"),
            10000);
    }
    window.show();

    // Then, in order: open the named style, select, take the screenshot.
    QTimer::singleShot(0, &window, [&] {
        // After a crash: offer what autosave kept (not when making a picture unattended).
        bool restored = false;
        if (!parser.isSet(screenshotOption))
            restored = window.offerRecovery();
        if (!args.isEmpty() && !restored)
            window.openFile(args.first(), parser.value(headOption));
        if (parser.isSet(importHairOption))
        {
            ReferenceHair::Alignment alignment;
            bool ok = true;
            if (parser.isSet(hairUnitsOption))
            {
                const QString unit = parser.value(hairUnitsOption);
                if (QStringList{"mm", "cm", "dm", "m"}.contains(unit))
                    alignment.declaredUnits = hair::make_length_unit(unit.toStdString());
                else
                {
                    std::fprintf(stderr, "hairstudio: --hair-units %s: expected mm, cm, dm or m\n",
                                 unit.toLocal8Bit().constData());
                    ok = false;
                }
            }
            if (parser.isSet(hairTransformOption))
            {
                const QStringList parts =
                    parser.value(hairTransformOption)
                        .split(QRegularExpression("[\\s,]+"), Qt::SkipEmptyParts);
                double v[8]{};
                bool numbers = parts.size() == 8;
                for (int i = 0; numbers && i < 8; ++i)
                    v[i] = parts[i].toDouble(&numbers);
                if (numbers)
                {
                    alignment.transform.scale = v[0];
                    alignment.transform.rotation = glm::dquat(v[1], v[2], v[3], v[4]);
                    alignment.transform.translation = glm::dvec3(v[5], v[6], v[7]);
                }
                else
                {
                    std::fprintf(stderr,
                                 "hairstudio: --hair-transform: expected 8 numbers: scale qw "
                                 "qx qy qz tx ty tz\n");
                    ok = false;
                }
            }
            if (ok)
                window.importReferenceHair(parser.value(importHairOption), alignment);
        }
        const double loaded_ms = static_cast<double>(startup.nsecsElapsed()) / 1e6;
        if (parser.isSet(viewOption))
        {
            static const std::map<QString, HairView::CameraView> views{
                {"front", HairView::CameraView::Front},
                {"side", HairView::CameraView::Side},
                {"top", HairView::CameraView::Top},
                {"back", HairView::CameraView::Back}};
            const auto it = views.find(parser.value(viewOption).toLower());
            if (it != views.end())
                window.view()->setCameraView(it->second);
            else
                std::fprintf(stderr, "hairstudio: --view %s: expected front, side, top or back\n",
                             parser.value(viewOption).toLocal8Bit().constData());
        }
        if (parser.isSet(selectWispOption))
        {
            const auto id = parser.value(selectWispOption).toUInt();
            window.view()->selectWisp(id);
            if (parser.isSet(selectPointOption) && session.wisp(id))
                window.view()->selectControlPoint(parser.value(selectPointOption).toULong());
        }
        if (parser.isSet(frameOption))
            window.view()->frameSelection();
        if (parser.isSet(statisticsOption))
        {
            const QString scope = parser.value(statisticsOption).toLower();
            if (scope != "wisp" && scope != "style" && scope != "reference" &&
                scope != "comparison")
                std::fprintf(stderr,
                             "hairstudio: --show-statistics %s: expected wisp, style, reference "
                             "or comparison\n",
                             scope.toLocal8Bit().constData());
            window.statisticsDock()->setScope(scope == "style" ? StatisticsModel::Scope::Style
                                              : scope == "reference"
                                                  ? StatisticsModel::Scope::Reference
                                                  : StatisticsModel::Scope::Wisp);
            if (scope == "comparison")
            {
                window.statisticsDock()->showTab(1);
                if (window.referenceHair()->isLoaded())
                    window.compareWithReference();
            }
            window.statisticsDock()->show();
            window.statisticsDock()->raise();
        }
        if (parser.isSet(densityOption))
            window.action("actionDensityMap")->setChecked(true);
        for (const QString& layer : parser.value(hideOption).split(',', Qt::SkipEmptyParts))
        {
            if (layer.trimmed() == "hair")
                window.action("actionShowHair")->setChecked(false);
            else if (layer.trimmed() == "keys")
                window.action("actionShowKeys")->setChecked(false);
            else
                std::fprintf(stderr, "hairstudio: --hide %s: expected hair or keys\n",
                             layer.toLocal8Bit().constData());
        }
        if (parser.isSet(screenshotOption))
        {
            // The picture shows the statistics of what it shows: finish them first.
            StatisticsModel* statistics = window.statisticsModel();
            if (statistics->isWanted(StatisticsModel::Scope::Wisp) ||
                statistics->isWanted(StatisticsModel::Scope::Style) ||
                statistics->isWanted(StatisticsModel::Scope::Reference))
            {
                statistics->updateNow();
                window.statisticsDock()->refresh();
                std::fprintf(
                    stderr,
                    "hairstudio: statistics: wisp %.1f ms, style %.1f ms snapshot + %.1f ms "
                    "computation, dock drawn in %.1f ms\n",
                    statistics->wispComputeMs(), statistics->styleSnapshotMs(),
                    statistics->styleComputeMs(), window.statisticsDock()->lastRefreshMs());
            }
            // The picture a user sees: the full detail drawn the way the window draws it (one
            // group of wisps a frame after the first), then grabbed.
            QCoreApplication::processEvents();
            window.view()->render();
            QElapsedTimer limit;
            limit.start();
            while (window.view()->refresh()->isRefining() && limit.elapsed() < 60000)
                QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
            const double drawn_ms = static_cast<double>(startup.nsecsElapsed()) / 1e6;
            // What one frame of the whole view costs, everything in one frame: the mean of a few,
            // each waited for (software OpenGL draws at the flush).
            vtkRenderWindow* renderWindow = window.view()->vtkWidget()->renderWindow();
            constexpr int frames = 4;
            QElapsedTimer frameTimer;
            frameTimer.start();
            // And the processor time it takes (all threads, Mesa's included): on a busy machine
            // the wall time says more about the others.
            const std::clock_t cpuStart = std::clock();
            for (int i = 0; i < frames; ++i)
            {
                window.view()->finishDrawing();
                renderWindow->MakeCurrent();
                renderWindow->WaitForCompletion();
            }
            const double frame_ms = static_cast<double>(frameTimer.nsecsElapsed()) / 1e6 / frames;
            const double frame_cpu_ms =
                1000.0 * static_cast<double>(std::clock() - cpuStart) / CLOCKS_PER_SEC / frames;
            const QString path = parser.value(screenshotOption);
            const bool ok = window.grab().save(path);
            std::fprintf(stderr,
                         "hairstudio: %s %s after %.0f ms (window shown and style loaded and "
                         "generated at %.0f ms, hair drawn in full at %.0f ms; the whole view in "
                         "one frame %.1f ms, %.1f ms of processor time)\n",
                         ok ? "saved" : "could not save", path.toLocal8Bit().constData(),
                         static_cast<double>(startup.nsecsElapsed()) / 1e6, loaded_ms, drawn_ms,
                         frame_ms, frame_cpu_ms);
            QApplication::exit(ok ? 0 : 1);
        }
    });
    return app.exec();
}
