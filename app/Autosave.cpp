#include "Autosave.h"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <filesystem>
#include <random>

#include <QCoreApplication>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QStandardPaths>
#include <QSysInfo>
#include <QUndoStack>

#include <sys/types.h>
#include <unistd.h>

#include "StyleSession.h"
#include "hair/base/atomic_file.h"
#include "hair/base/errors.h"
#include "hair/style/style_document.h"
#include "hair/style/style_json.h"

namespace {

std::string toStd(const QString& s)
{
    return s.toUtf8().toStdString();
}

bool processAlive(qint64 pid)
{
    if (pid <= 0)
        return false;
    return ::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM;
}

} // namespace

Autosave::Autosave(StyleSession* session, QString directory, int intervalSeconds, QObject* parent)
    : QObject(parent), session_(session), directory_(std::move(directory))
{
    std::random_device entropy;
    id_ =
        QString("%1-%2").arg(QCoreApplication::applicationPid()).arg(entropy(), 8, 16, QChar('0'));
    timer_.setSingleShot(true);
    connect(&timer_, &QTimer::timeout, this, [this] { flush(); });
    setInterval(intervalSeconds);
    connect(session_->undoStack(), &QUndoStack::indexChanged, this, &Autosave::onChanged_);
    connect(session_, &StyleSession::dirtyChanged, this, [this](bool dirty) {
        if (dirty)
            onChanged_();
        else
            removeFiles_();
    });
    connect(session_, &StyleSession::documentReset, this, [this] {
        // The document it guarded is gone: saved or discarded by the user (a restored recovery
        // is dirty from the start and gets its own file at the next change or flush).
        removeFiles_();
        pending_ = session_->isDirty();
        if (pending_ && intervalSeconds_ > 0)
            timer_.start(intervalSeconds_ * 1000);
    });
}

Autosave::~Autosave()
{
    removeFiles_();
}

QString Autosave::defaultDirectory()
{
    return QDir(QStandardPaths::writableLocation(QStandardPaths::AppLocalDataLocation))
        .filePath("recovery");
}

void Autosave::setInterval(int seconds)
{
    intervalSeconds_ = std::max(0, seconds);
    if (intervalSeconds_ == 0)
        timer_.stop();
    else if (pending_ && !timer_.isActive())
        timer_.start(intervalSeconds_ * 1000);
}

QString Autosave::recoveryFile() const
{
    return written_ ? QDir(directory_).filePath(id_ + ".style.json") : QString();
}

void Autosave::onChanged_()
{
    if (!session_->isDirty())
        return;
    pending_ = true;
    if (intervalSeconds_ > 0 && !timer_.isActive())
        timer_.start(intervalSeconds_ * 1000);
}

bool Autosave::flush()
{
    timer_.stop();
    if (!pending_ || !session_->isDirty() || !session_->hasHead())
        return true;
    const QString style = QDir(directory_).filePath(id_ + ".style.json");
    const QString meta = QDir(directory_).filePath(id_ + ".meta.json");
    try
    {
        if (!QDir().mkpath(directory_))
            throw hair::IOException(toStd(directory_) + ": cannot create the recovery folder");
        hair::StyleDocument doc = session_->document();
        // The head as an absolute path: the recovery folder is not where the style lives.
        const std::string head = session_->head().source_path();
        if (!head.empty())
            doc.head.path = std::filesystem::absolute(head).lexically_normal().string();
        hair::write_file_atomically(toStd(style), hair::serialize_style(doc));
        QJsonObject info{{"format", "hair-studio-recovery"},
                         {"version", 1},
                         {"original_path", session_->filePath()},
                         {"name", session_->displayName()},
                         {"saved_at", QDateTime::currentDateTime().toString(Qt::ISODateWithMs)},
                         {"host", QSysInfo::machineHostName()},
                         {"pid", QCoreApplication::applicationPid()}};
        hair::write_file_atomically(toStd(meta), QJsonDocument(info).toJson().toStdString());
    }
    catch (const std::exception& e)
    {
        // Keep trying at the next change; the document itself is untouched.
        emit failed(tr("Autosave failed: %1").arg(QString::fromUtf8(e.what())));
        return false;
    }
    pending_ = false;
    written_ = true;
    emit saved(style);
    return true;
}

void Autosave::removeFiles_()
{
    timer_.stop();
    pending_ = false;
    if (!written_)
        return;
    QFile::remove(QDir(directory_).filePath(id_ + ".style.json"));
    QFile::remove(QDir(directory_).filePath(id_ + ".meta.json"));
    written_ = false;
}

std::vector<Autosave::Recovery> Autosave::orphans(const QString& directory)
{
    std::vector<Recovery> found;
    const QDir dir(directory);
    const QString host = QSysInfo::machineHostName();
    for (const QFileInfo& metaInfo : dir.entryInfoList({"*.meta.json"}, QDir::Files))
    {
        QFile file(metaInfo.filePath());
        if (!file.open(QIODevice::ReadOnly))
            continue;
        const QJsonObject info = QJsonDocument::fromJson(file.readAll()).object();
        if (info.value("format").toString() != "hair-studio-recovery")
            continue;
        if (info.value("host").toString() == host &&
            (processAlive(info.value("pid").toVariant().toLongLong()) &&
             info.value("pid").toVariant().toLongLong() != QCoreApplication::applicationPid()))
            continue; // a Hair Studio that is still running
        const QString id = metaInfo.fileName().chopped(int(QString(".meta.json").size()));
        Recovery r;
        r.metaFile = metaInfo.filePath();
        r.styleFile = dir.filePath(id + ".style.json");
        if (!QFileInfo::exists(r.styleFile))
            continue;
        r.originalPath = info.value("original_path").toString();
        r.name = info.value("name").toString();
        r.savedAt = QDateTime::fromString(info.value("saved_at").toString(), Qt::ISODateWithMs);
        found.push_back(r);
    }
    std::sort(found.begin(), found.end(),
              [](const Recovery& a, const Recovery& b) { return a.savedAt > b.savedAt; });
    return found;
}

void Autosave::discard(const Recovery& recovery)
{
    QFile::remove(recovery.styleFile);
    QFile::remove(recovery.metaFile);
}
