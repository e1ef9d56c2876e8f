// Hair shading in the real window (View > Hair Shading): one wisp bent over the forehead, drawn
// in flat per-wisp colours and lit as hair, seen from the side. Flat is the wisp's colour from
// root to tip; lit goes from the root colour to the tip colour, is darker at the roots and has a
// white highlight. The mode and the settings are kept in QSettings and come back at the next
// start; the View menu switches the mode. Runs under Xvfb (xcb), as test_main_window does; the
// two pictures are saved beside the binary (hair_shading_flat.png, hair_shading_lit.png).

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include <QAction>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QImage>
#include <QSettings>
#include <QTemporaryDir>
#include <QVTKOpenGLNativeWidget.h>
#include <QtTest>
#include <glm/geometric.hpp>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkRenderer.h>

#include "HairShadingDock.h"
#include "HairView.h"
#include "MainWindow.h"
#include "StyleSession.h"
#include "hair/geometry/mesh.h"
#include "window_fixtures.h"

namespace {

using Settings = hairvtk::HairShadingSettings;

int brightness(QRgb c)
{
    return qRed(c) + qGreen(c) + qBlue(c);
}

//! Mean colour of the hair pixels (those of `mask`) of `image` in the band of root-to-tip
//! parameters [u0, u1), over every strand of `strands`, and how many pixels went into it.
struct Band
{
    std::array<double, 3> rgb{0.0, 0.0, 0.0};
    int pixels{0};
    double sum() const { return rgb[0] + rgb[1] + rgb[2]; }
};

} // namespace

class TestHairShading : public QObject
{
    Q_OBJECT

private:
    HairView* view() const { return window_->view(); }
    vtkRenderer* renderer() const { return view()->renderer(); }

    //! World to image pixel (the grab is the view's framebuffer, origin top-left).
    QPoint toImage(const glm::dvec3& p, int height) const
    {
        renderer()->SetWorldPoint(p.x, p.y, p.z, 1.0);
        renderer()->WorldToDisplay();
        double d[3];
        renderer()->GetDisplayPoint(d);
        return {static_cast<int>(std::lround(d[0])),
                static_cast<int>(std::lround(height - 1 - d[1]))};
    }

    //! The wisp's strand points with root-to-tip parameter (index over size) in [u0, u1), as
    //! image pixels: the mean colour there of the pixels that `mask` says are hair.
    Band band(const QImage& image, const QImage& mask, double u0, double u1) const
    {
        Band b;
        const hair::HairStrands& strands = session_->strands(wisp_);
        std::vector<char> seen(static_cast<std::size_t>(image.width() * image.height()), 0);
        for (std::size_t s = 0; s < strands.strand_count(); ++s)
        {
            const std::uint32_t n = strands.strand_size(s);
            const float* p = strands.strand_points(s);
            for (std::uint32_t i = 0; i < n; ++i)
            {
                const double u = n > 1 ? double(i) / double(n - 1) : 0.0;
                if (u < u0 || u >= u1)
                    continue;
                const QPoint q = toImage({p[3 * i], p[3 * i + 1], p[3 * i + 2]}, image.height());
                if (!image.rect().contains(q))
                    continue;
                const auto k = static_cast<std::size_t>(q.y() * image.width() + q.x());
                if (seen[k] || qRed(mask.pixel(q)) == 0)
                    continue;
                seen[k] = 1;
                const QRgb c = image.pixel(q);
                b.rgb[0] += qRed(c);
                b.rgb[1] += qGreen(c);
                b.rgb[2] += qBlue(c);
                ++b.pixels;
            }
        }
        for (double& c : b.rgb)
            c /= std::max(1, b.pixels);
        return b;
    }

    //! White where `withHair` differs from `without` by more than 30 (of 765): the hair's pixels.
    static QImage hairMask(const QImage& withHair, const QImage& without)
    {
        QImage mask(withHair.size(), QImage::Format_RGB32);
        for (int y = 0; y < mask.height(); ++y)
            for (int x = 0; x < mask.width(); ++x)
            {
                const QRgb a = withHair.pixel(x, y), b = without.pixel(x, y);
                const int d = std::abs(qRed(a) - qRed(b)) + std::abs(qGreen(a) - qGreen(b)) +
                              std::abs(qBlue(a) - qBlue(b));
                mask.setPixel(x, y, d > 30 ? 0xffffffff : 0xff000000);
            }
        return mask;
    }

    QImage grab() { return view()->grabImage().convertToFormat(QImage::Format_RGB32); }

    std::unique_ptr<QTemporaryDir> tmp_;
    std::unique_ptr<StyleSession> session_;
    std::unique_ptr<MainWindow> window_;
    apptest::DialogCloser dialogCloser_;
    std::uint32_t wisp_{0};

private slots:
    void initTestCase()
    {
        APPTEST_REQUIRE_WINDOW("the VTK view needs");
        tmp_ = std::make_unique<QTemporaryDir>();
        QVERIFY(tmp_->isValid());
        apptest::isolateSettings(*tmp_, "test_hair_shading");
        dialogCloser_.start(100);

        session_ = std::make_unique<StyleSession>();
        session_->newStyle(StyleSession::loadDefaultHead());
        window_ = std::make_unique<MainWindow>(session_.get());
        window_->resize(1000, 700);
        window_->show();
        QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
        QTRY_VERIFY(view()->vtkWidget()->renderWindow()->GetSize()[0] > 100);

        // Fresh settings: lit, the default look.
        QCOMPARE(view()->hairShading().mode, Settings::Mode::Lit);
        QVERIFY(window_->action("actionShadingLit")->isChecked());

        // One wisp on the scalp triangles nearest the top front of the head, its key strand
        // bent up, forward and down in front of the forehead.
        const hair::Head& head = session_->head();
        const hair::TriangleMesh& mesh = head.mesh();
        glm::dvec3 lo(1e300), hi(-1e300);
        for (const glm::dvec3& p : mesh.positions)
        {
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        const glm::dvec3 centre = 0.5 * (lo + hi);
        const double size = hi.y - lo.y;
        const glm::dvec3 target = centre + glm::dvec3(0.0, 0.45 * size, 0.25 * size);
        std::vector<std::uint32_t> scalp = head.scalp_triangles();
        std::sort(scalp.begin(), scalp.end(), [&](std::uint32_t a, std::uint32_t b) {
            return glm::length(hair::triangle_centroid(mesh, a) - target) <
                   glm::length(hair::triangle_centroid(mesh, b) - target);
        });
        scalp.resize(std::min<std::size_t>(scalp.size(), 40));
        const auto id = session_->createWisp(scalp);
        QVERIFY(id.has_value());
        wisp_ = *id;
        QVERIFY(session_->setWispColour(wisp_, {0.5f, 0.5f, 0.5f}));
        const hair::Wisp* w = session_->wisp(wisp_);
        const glm::dvec3 root = w->control_points.front().position;
        const double r = 0.25 * size;
        const std::size_t n = w->control_points.size();
        for (std::size_t k = 1; k < n; ++k)
        {
            // Up from the root, forward, then down in front of the face: 150 degrees of a circle.
            const double a = 2.618 * double(k) / double(n - 1);
            const glm::dvec3 p = root + glm::dvec3(0.0, r * std::sin(a), r * (1.0 - std::cos(a)));
            QVERIFY(session_->moveControlPoint(wisp_, k, p));
        }
        QVERIFY(session_->strands(wisp_).strand_count() > 10);
        window_->action("actionShowKeys")->setChecked(false);
        view()->setCameraView(HairView::CameraView::Side);
    }

    void cleanup()
    {
        QVERIFY2(dialogCloser_.texts.isEmpty(), qPrintable(dialogCloser_.texts.join("\n")));
    }

    void cleanupTestCase()
    {
        window_.reset();
        session_.reset();
    }

    void litHasTheRootToTipColoursDarkerRootsAndAWhiteHighlightFlatHasTheWispColour()
    {
        Settings flat;
        flat.mode = Settings::Mode::PerWispColour;
        window_->setHairShading(flat, false);
        const QImage flatImage = grab();
        window_->action("actionShowHair")->setChecked(false);
        const QImage noHair = grab();
        window_->action("actionShowHair")->setChecked(true);
        const QImage mask = hairMask(flatImage, noHair);
        flatImage.save(
            QDir(QCoreApplication::applicationDirPath()).filePath("hair_shading_flat.png"));

        // Flat: the wisp's grey, unlit, at the root and towards the tip.
        for (const auto& [u0, u1] : {std::pair{0.05, 0.25}, std::pair{0.55, 0.75}})
        {
            const Band b = band(flatImage, mask, u0, u1);
            QVERIFY2(b.pixels > 20, qPrintable(QString("%1 hair pixels").arg(b.pixels)));
            for (double c : b.rgb)
                QVERIFY2(std::abs(c - 0.5 * 255) < 4.0,
                         qPrintable(QString("flat %1..%2: %3").arg(u0).arg(u1).arg(c)));
        }

        // Lit: blue roots, red tips.
        Settings lit;
        lit.rootColour = {0.1f, 0.1f, 0.8f};
        lit.tipColour = {0.8f, 0.1f, 0.1f};
        window_->setHairShading(lit, false);
        QVERIFY(window_->action("actionShadingLit")->isChecked());
        const QImage litImage = grab();
        litImage.save(
            QDir(QCoreApplication::applicationDirPath()).filePath("hair_shading_lit.png"));
        const QImage litMask = hairMask(litImage, noHair);
        const Band root = band(litImage, litMask, 0.05, 0.25);
        const Band tip = band(litImage, litMask, 0.55, 0.75);
        QVERIFY2(root.pixels > 20 && tip.pixels > 20,
                 qPrintable(QString("%1 and %2 hair pixels").arg(root.pixels).arg(tip.pixels)));
        const auto show = [](const Band& b) {
            return QString("(%1, %2, %3)").arg(b.rgb[0]).arg(b.rgb[1]).arg(b.rgb[2]);
        };
        QVERIFY2(root.rgb[2] > root.rgb[0] + 10.0, qPrintable("root " + show(root)));
        QVERIFY2(tip.rgb[0] > tip.rgb[2] + 10.0, qPrintable("tip " + show(tip)));
        const Band middle = band(litImage, litMask, 0.3, 0.5);
        QVERIFY2(root.sum() < middle.sum(),
                 qPrintable("roots not darker: " + show(root) + " " + show(middle)));

        // The brightness changes along the strands (the light, the highlights, the shadows),
        // where flat is one grey.
        std::vector<double> along;
        for (int k = 0; k < 8; ++k)
        {
            const Band b = band(litImage, litMask, 0.1 * k + 0.05, 0.1 * k + 0.15);
            if (b.pixels > 5)
                along.push_back(b.sum());
        }
        QVERIFY(along.size() >= 6);
        const auto [lo, hi] = std::minmax_element(along.begin(), along.end());
        QVERIFY2(*hi - *lo > 60.0, qPrintable(QString("%1 to %2").arg(*lo).arg(*hi)));

        // A white highlight: hair pixels whose darkest channel is well above what the blue and
        // red colours have in theirs (0.1 * 255 = 26) and above the flat grey.
        int highlight = 0;
        for (int y = 0; y < litImage.height(); ++y)
            for (int x = 0; x < litImage.width(); ++x)
                if (qRed(litMask.pixel(x, y)) != 0)
                {
                    const QRgb c = litImage.pixel(x, y);
                    if (std::min({qRed(c), qGreen(c), qBlue(c)}) > 90 &&
                        brightness(c) > 3 * 128 + 30)
                        ++highlight;
                }
        QVERIFY2(highlight >= 5, qPrintable(QString("%1 highlight pixels").arg(highlight)));
    }

    void theViewMenuSwitchesTheModeAndTheSettingsAreKept()
    {
        window_->action("actionShadingFlat")->trigger();
        QCOMPARE(view()->hairShading().mode, Settings::Mode::PerWispColour);
        auto* mode = window_->hairShadingDock()->findChild<QComboBox*>("shadingMode");
        QVERIFY(mode);
        QCOMPARE(mode->currentIndex(), 1);
        QCOMPARE(QSettings().value("view/hairShading/mode").toString(), QString("flat"));

        // The dock's controls change the view and the settings.
        mode->setCurrentIndex(0);
        QCOMPARE(view()->hairShading().mode, Settings::Mode::Lit);
        QVERIFY(window_->action("actionShadingLit")->isChecked());
        auto* strength = window_->hairShadingDock()->findChild<QDoubleSpinBox*>("primaryStrength");
        QVERIFY(strength);
        strength->setValue(1.25);
        QCOMPARE(view()->hairShading().primary.strength, 1.25f);
        QCOMPARE(QSettings().value("view/hairShading/primaryStrength").toDouble(), 1.25);
        Settings tinted = view()->hairShading();
        tinted.rootColour = {0.0f, 1.0f, 0.0f};
        window_->hairShadingDock()->applySettings(tinted);
        QCOMPARE(QSettings().value("view/hairShading/rootColour").toString(), QString("#00ff00"));
        window_->action("actionShadingFlat")->trigger();

        // The next start: flat, the strength and the colour as left.
        StyleSession other;
        other.newStyle(StyleSession::loadDefaultHead());
        MainWindow again(&other);
        QCOMPARE(again.view()->hairShading().mode, Settings::Mode::PerWispColour);
        QVERIFY(again.action("actionShadingFlat")->isChecked());
        QCOMPARE(again.view()->hairShading().primary.strength, 1.25f);
        QCOMPARE(again.view()->hairShading().rootColour, (std::array<float, 3>{0.0f, 1.0f, 0.0f}));
        QCOMPARE(again.hairShadingDock()->findChild<QComboBox*>("shadingMode")->currentIndex(), 1);

        // Settings that are not understood give the defaults.
        QSettings().setValue("view/hairShading/primaryExponent", "lots");
        QSettings().setValue("view/hairShading/tipColour", "not a colour");
        const Settings loaded = HairShadingDock::loadSettings();
        QCOMPARE(loaded.primary.exponent, Settings().primary.exponent);
        QCOMPARE(loaded.tipColour, Settings().tipColour);
    }
};

QTEST_MAIN(TestHairShading)
#include "test_hair_shading.moc"
