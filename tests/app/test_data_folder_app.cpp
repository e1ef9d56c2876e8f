// The application's data folder is libhair's (hair::data_folder): $HAIR_STUDIO_DATA when set (an
// error naming it when it is not a folder), else the build tree's share/hairstudio/data.
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QTemporaryDir>
#include <QtTest>

#include "StyleSession.h"
#include "hair/base/errors.h"

class TestDataFolderApp : public QObject
{
    Q_OBJECT

private slots:
    void cleanup() { qunsetenv("HAIR_STUDIO_DATA"); }

    void withoutTheVariableTheBuildTreesDataFolderIsUsed()
    {
        qunsetenv("HAIR_STUDIO_DATA");
        const QFileInfo style(StyleSession::defaultStylePath());
        QVERIFY2(style.exists(), qPrintable(style.filePath()));
        QVERIFY2(style.filePath().endsWith("share/hairstudio/data/styles/smooth_medium.json"),
                 qPrintable(style.filePath()));
        QCOMPARE(style.canonicalFilePath(),
                 QFileInfo(HAIR_DATA_DIR "/styles/smooth_medium.json").canonicalFilePath());
        QCOMPARE(StyleSession::loadDefaultHead()->mesh().triangle_count(), 20480u);
    }

    void hairStudioDataIsHonoured()
    {
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        QVERIFY(QDir(dir.path()).mkdir("styles"));
        QVERIFY(
            QFile::copy(HAIR_DATA_DIR "/mannequin_head.obj", dir.filePath("mannequin_head.obj")));
        QVERIFY(QFile::copy(HAIR_DATA_DIR "/mannequin_head.scalp.txt",
                            dir.filePath("mannequin_head.scalp.txt")));
        qputenv("HAIR_STUDIO_DATA", dir.path().toLocal8Bit());
        QCOMPARE(StyleSession::defaultStylePath(), dir.filePath("styles/smooth_medium.json"));
        const auto head = StyleSession::loadDefaultHead();
        QCOMPARE(QString::fromStdString(head->source_path()), dir.filePath("mannequin_head.obj"));

        // The variable's folder is the only one looked in: without a head there, none loads.
        QVERIFY(QFile::remove(dir.filePath("mannequin_head.obj")));
        QVERIFY_EXCEPTION_THROWN(StyleSession::loadDefaultHead(), hair::IOException);
    }

    void hairStudioDataThatIsNotAFolderIsAnErrorNamingIt()
    {
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        const QString missing = dir.filePath("missing");
        qputenv("HAIR_STUDIO_DATA", missing.toLocal8Bit());
        try
        {
            StyleSession::loadDefaultHead();
            QFAIL("loaded a head from a data folder that does not exist");
        }
        catch (const hair::IOException& e)
        {
            const QString message = QString::fromUtf8(e.what());
            QVERIFY2(message.contains("HAIR_STUDIO_DATA=" + missing + " is not a folder"),
                     qPrintable(message));
        }
        QVERIFY_EXCEPTION_THROWN(StyleSession::defaultStylePath(), hair::IOException);
    }
};

QTEST_MAIN(TestDataFolderApp)
#include "test_data_folder_app.moc"
