// The catalogue of broken inputs (tests/catalogue/MANIFEST.tsv) through the application's loading
// code: StyleSession::importHead for every mesh, StyleSession::openStyle and
// StyleSession::loadStyle for every style. A broken file must throw a hair::HairError whose
// message names it, leave the open session exactly as it was (document, file, head, strands,
// undo history, no reset announced) and crash nothing; an "ok" mesh must import.
// (Hair files have no loader in the application yet: tests/libhair/test_catalogue.cpp.)
#include <memory>
#include <optional>
#include <string>

#include <QSignalSpy>
#include <QtTest>

#include "StyleSession.h"
#include "catalogue.h"
#include "hair/base/errors.h"

namespace {

const QString catalogueDir = QStringLiteral(HAIR_TEST_CATALOGUE_DIR);

//! What a refused load must leave as it was.
struct SessionState
{
    hair::StyleDocument doc;
    QString path;
    std::shared_ptr<const hair::Head> head;
    std::size_t strands{0};
    int undoCount{0};
    bool dirty{false};

    explicit SessionState(StyleSession& s)
        : doc(s.document()), path(s.filePath()), head(s.sharedHead()),
          strands(s.totalStrandCount()), undoCount(s.undoStack()->count()), dirty(s.isDirty())
    {}
    bool operator==(const SessionState& o) const
    {
        return doc == o.doc && path == o.path && head == o.head && strands == o.strands &&
               undoCount == o.undoCount && dirty == o.dirty;
    }
};

// The message of the hair::HairError `f` throws; nullopt when it throws nothing. Any other
// exception escapes and fails the test.
template <class F>
std::optional<std::string> hairErrorOf(F&& f)
{
    try
    {
        f();
    }
    catch (const hair::HairError& e)
    {
        return std::string(e.what());
    }
    return std::nullopt;
}

} // namespace

class TestCatalogueApp : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase()
    {
        entries_ = hair::test::read_catalogue(catalogueDir.toStdString());
        QVERIFY(entries_.size() >= 40);
    }

    // Every row starts from a session holding a valid style with its strands, and one edit.
    void init()
    {
        session_ = std::make_unique<StyleSession>();
        session_->openStyle(catalogueDir + "/valid/style.json");
        QVERIFY(session_->totalStrandCount() > 0);
        QVERIFY(session_->renameWisp(session_->document().wisps.front().id, "edited"));
    }
    void cleanup() { session_.reset(); }

    void importHeadRefusesBrokenMeshesAndLeavesTheSession_data() { rows("mesh"); }
    void importHeadRefusesBrokenMeshesAndLeavesTheSession()
    {
        QFETCH(QString, file);
        QFETCH(bool, ok);
        const QString path = catalogueDir + "/" + file;
        const SessionState before(*session_);
        QSignalSpy resets(session_.get(), &StyleSession::documentReset);
        const std::optional<std::string> error = hairErrorOf([&] {
            session_->importHead(path, hair::LengthUnit{"cm", 1.0});
        });
        if (ok)
        {
            QVERIFY2(!error, error ? error->c_str() : "");
            QVERIFY(session_->hasHead());
            QVERIFY(session_->head().mesh().triangle_count() > 0);
            QCOMPARE(resets.count(), 1);
            return;
        }
        QVERIFY2(error, "imported a broken mesh");
        QVERIFY2(error->find(QFileInfo(file).fileName().toStdString()) != std::string::npos,
                 error->c_str());
        QVERIFY(SessionState(*session_) == before);
        QCOMPARE(resets.count(), 0);
    }

    void openStyleRefusesBrokenStylesAndLeavesTheSession_data() { rows("style"); }
    void openStyleRefusesBrokenStylesAndLeavesTheSession()
    {
        QFETCH(QString, file);
        QFETCH(bool, ok);
        QVERIFY2(!ok, "the catalogue has no style expected to load");
        const QString path = catalogueDir + "/" + file;
        const SessionState before(*session_);
        QSignalSpy resets(session_.get(), &StyleSession::documentReset);
        const std::optional<std::string> error = hairErrorOf([&] { session_->openStyle(path); });
        QVERIFY2(error, "opened a broken style");
        QVERIFY2(error->find(QFileInfo(file).fileName().toStdString()) != std::string::npos,
                 error->c_str());
        QVERIFY(SessionState(*session_) == before);
        QCOMPARE(resets.count(), 0);

        // The worker-thread half of opening, on its own: the same refusal, nothing returned.
        const std::optional<std::string> loadError =
            hairErrorOf([&] { StyleSession::loadStyle(path, {}, 1.0); });
        QVERIFY2(loadError, "loadStyle accepted a broken style");
        QCOMPARE(*loadError, *error);
    }

private:
    void rows(const char* kind)
    {
        QTest::addColumn<QString>("file");
        QTest::addColumn<bool>("ok");
        for (const hair::test::CatalogueEntry& e : entries_)
            if (e.kind == kind)
                QTest::newRow(e.file.c_str()) << QString::fromStdString(e.file) << e.ok();
    }

    std::vector<hair::test::CatalogueEntry> entries_;
    std::unique_ptr<StyleSession> session_;
};

QTEST_GUILESS_MAIN(TestCatalogueApp)
#include "test_catalogue_app.moc"
