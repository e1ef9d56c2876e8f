#pragma once
// Fixtures for recovery tests: what a crashed Hair Studio leaves in its recovery folder.

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonDocument>
#include <QJsonObject>
#include <QtTest>

#include <sys/wait.h>
#include <unistd.h>

namespace apptest {

//! The id of a process that has exited (and been reaped): no process has it now, barring reuse
//! within microseconds.
inline qint64 deadPid()
{
    const pid_t child = ::fork();
    if (child == 0)
        ::_exit(0);
    int status = 0;
    ::waitpid(child, &status, 0);
    return child;
}

//! Copies a recovery to `to` as if its process had crashed, with `pid` as the writer.
inline void leaveAsCrashed(const QString& styleFile, const QString& to, qint64 pid)
{
    const QString id = QFileInfo(styleFile).fileName().chopped(int(QString(".style.json").size()));
    const QString from = QFileInfo(styleFile).absolutePath();
    QVERIFY(QFile::copy(styleFile, QDir(to).filePath(id + ".style.json")));
    QFile meta(QDir(from).filePath(id + ".meta.json"));
    QVERIFY(meta.open(QIODevice::ReadOnly));
    QJsonObject info = QJsonDocument::fromJson(meta.readAll()).object();
    info["pid"] = pid;
    QFile out(QDir(to).filePath(id + ".meta.json"));
    QVERIFY(out.open(QIODevice::WriteOnly));
    out.write(QJsonDocument(info).toJson());
}

} // namespace apptest
