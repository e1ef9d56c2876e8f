#pragma once

#include <QDateTime>
#include <QObject>
#include <QString>
#include <QTimer>

#include <vector>

class StyleSession;

//! Autosave and crash recovery. While the session's document has unsaved changes, it is written
//! to a recovery file `interval` seconds after the first change not yet autosaved (with
//! hair::write_file_atomically, so a crash during the autosave leaves the previous one). The
//! recovery files are removed when the changes stop being unsaved: a clean save, undo back to
//! the saved state, or the document being replaced or closed (the user saved or discarded; the
//! destructor counts as a close). After a crash they stay, and the next start finds them
//! (orphans()) and offers to restore them.
//!
//! A recovery is two files in the recovery folder: `<id>.style.json`, the document with its head
//! path made absolute, and `<id>.meta.json`: the original file path ("" for an untitled style),
//! the document's name, the time of the autosave, and the host and process id that wrote it, so
//! that a running Hair Studio's recovery is never offered to another one.
class Autosave : public QObject
{
    Q_OBJECT

public:
    //! `directory` is created when needed. `intervalSeconds` 0 turns autosave off.
    Autosave(StyleSession* session, QString directory, int intervalSeconds,
             QObject* parent = nullptr);
    ~Autosave() override;

    //! The recovery folder of this user: <AppLocalDataLocation>/recovery.
    static QString defaultDirectory();

    void setInterval(int seconds);
    int interval() const { return intervalSeconds_; }
    QString directory() const { return directory_; }
    //! This session's recovery file (the document), or empty while there is none.
    QString recoveryFile() const;
    //! Writes the recovery file now if there are unsaved changes not yet autosaved. Returns
    //! false and emits failed() when it cannot be written (the document is unaffected).
    bool flush();

    struct Recovery
    {
        QString styleFile; //!< the autosaved document
        QString metaFile;
        QString originalPath; //!< where the document was saved before, "" if never
        QString name;         //!< the document's display name then
        QDateTime savedAt;    //!< local time of the autosave
    };
    //! Recoveries in `directory` left by Hair Studio processes that are no longer running (on
    //! this host; those of other hosts are always listed), newest first. Unreadable leftovers
    //! are skipped. Files bearing this process's id count as left over (a crashed process whose
    //! id was reused): call it before this process autosaves, as the start-up does.
    static std::vector<Recovery> orphans(const QString& directory);
    //! Deletes a recovery's two files.
    static void discard(const Recovery& recovery);

signals:
    void saved(const QString& file);
    void failed(const QString& message);

private:
    void onChanged_();
    void removeFiles_();

    StyleSession* session_;
    QString directory_;
    QString id_;
    int intervalSeconds_{60};
    QTimer timer_;
    bool pending_{false};
    bool written_{false};
};
