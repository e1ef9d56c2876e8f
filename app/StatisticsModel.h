#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <utility>

#include <QFutureWatcher>
#include <QObject>
#include <QString>
#include <QTimer>

#include "hair/analysis/hair_statistics.h"
#include "hair/experiments/provenance.h"

class ReferenceHair;
class StyleSession;
namespace hair {
struct ReferenceStatistics;
}

//! The statistics of the open style, kept up to date for the statistics dock and the root density
//! map: the figures of the selected wisp (hair::wisp_statistics on its strands) and of the whole
//! style (hair::style_statistics on StyleSession::styleStrands()). Every number comes from those
//! libhair functions; nothing is computed here.
//!
//! Figures are computed only while a consumer wants them (setWanted). Session changes restart a
//! debounce timer (delay(), 150 ms): a burst of edits, or a drag, is computed once it pauses. The
//! wisp's figures are computed on the GUI thread (a few milliseconds); the style's run on a worker
//! thread from a snapshot of the document and strands (taken on the GUI thread), one computation
//! at a time, so the window keeps drawing; a result older than the figures shown is dropped.
class StatisticsModel : public QObject
{
    Q_OBJECT

public:
    //! Reference: the figures of the reference hair (ReferenceHair's, computed on a worker thread
    //! while wanted, kept until the reference or the head changes).
    enum class Scope
    {
        Wisp,
        Style,
        Reference
    };

    explicit StatisticsModel(StyleSession* session, QObject* parent = nullptr);
    ~StatisticsModel() override;

    StyleSession* session() const { return session_; }
    const hair::StatisticsOptions& options() const { return options_; }

    //! The wisp whose figures are computed (the selected one); none clears them.
    void setWisp(std::optional<std::uint32_t> id);
    std::optional<std::uint32_t> wisp() const { return wisp_; }

    //! `consumer` (any address, e.g. the dock) wants, or no longer wants, the figures of `scope`.
    //! Wanted figures that are out of date are computed at once.
    void setWanted(const void* consumer, Scope scope, bool on);
    bool isWanted(Scope scope) const;

    //! The latest figures (null when there are none: no wisp, never wanted, or they failed; then
    //! error() says why, in plain words).
    std::shared_ptr<const hair::WispStatistics> wispStatistics() const { return wisp_stats_; }
    std::shared_ptr<const hair::StyleStatistics> styleStatistics() const { return style_stats_; }
    QString error(Scope scope) const;

    //! The reference hair whose figures the Reference scope shows (not owned; null: none).
    void setReference(ReferenceHair* reference);
    ReferenceHair* reference() const { return reference_; }
    //! ReferenceHair::statistics (computed with options()); null when there is no reference or
    //! while they are computed (error says why, empty while computing).
    std::shared_ptr<const hair::ReferenceStatistics> referenceStatistics() const;
    //! Whether the figures of `scope` are those of the session now: no change waits for the
    //! debounce timer and no computation runs.
    bool isCurrent(Scope scope) const;

    //! Brings the figures of every wanted scope (and of `also`, when given) up to date now, on
    //! this thread; a style computation running on the worker is left to finish and dropped.
    void updateNow(std::optional<Scope> also = std::nullopt);

    //! Milliseconds the last computation of each took: the wisp's, and the style's snapshot (on
    //! the GUI thread) and computation (on the worker or in updateNow).
    double wispComputeMs() const { return wisp_ms_; }
    double styleSnapshotMs() const { return style_snapshot_ms_; }
    double styleComputeMs() const { return style_compute_ms_; }
    //! Wisps whose strands the last style figures measured against the head (the others' had
    //! not changed since they were measured: their figures were kept).
    int styleWispsMeasured() const { return style_wisps_measured_; }

    //! The debounce delay after a session change, in milliseconds (default 150).
    void setDelay(int ms) { timer_.setInterval(ms); }
    int delay() const { return timer_.interval(); }

    //! Brings the figures of `scope` up to date and writes them as CSV with libhair's writer
    //! (hair::write_statistics for the style: the file `hairgen stats --out FILE.csv` writes for
    //! the same style; hair::write_wisp_statistics_csv for the wisp). The style's file gets the
    //! provenance sidecar FILE.csv.provenance.json that hairgen stats writes beside it
    //! (styleRecord), so that `hairgen reproduce` writes the same CSV again; when there can be
    //! none (styleRecord says why, in `note`), and for a wisp's file, there is no sidecar, and an
    //! old one at that path is removed (it would describe another file). Returns an empty string
    //! on success, else what went wrong in plain words; never throws.
    QString writeCsv(Scope scope, const QString& path, QString* note = nullptr);

    //! The record `hairgen stats --style S --head H --units U --out <path> --bins B --threads 0`
    //! writes, for the style's statistics as they are now: S the document's file, which must hold
    //! the document (saved, no unsaved changes: else the record would name another style), H the
    //! head file (with its own scalp, or the document's), every strand generated (not
    //! previewing). Null when there can be none, with `why` saying so in plain words.
    std::optional<hair::Provenance> styleRecord(const QString& path, QString* why) const;

signals:
    void wispStatisticsChanged();
    void styleStatisticsChanged();
    //! The reference hair was loaded, removed or moved, or the head changed.
    void referenceStatisticsChanged();

private:
    struct StyleResult
    {
        std::uint64_t serial{0};
        std::shared_ptr<const hair::StyleStatistics> stats;
        QString error;
        double ms{0.0};
        std::map<std::uint32_t, std::uint64_t> stamps; //!< the snapshot's strand stamps
        int measured{0}; //!< wisps measured against the head (not known from before)
    };
    struct StyleSnapshot;

    void wispTouched_(std::uint32_t id);
    void styleTouched_();
    void onTimeout_();
    void computeWisp_();
    //! Takes a snapshot now; null (with the error set and announced) when there is no head.
    std::shared_ptr<const StyleSnapshot> snapshot_();
    static StyleResult computeStyle_(const std::shared_ptr<const StyleSnapshot>& snapshot,
                                     std::uint64_t serial);
    void startStyle_();
    void adoptStyle_(StyleResult result);

    StyleSession* session_;
    ReferenceHair* reference_{nullptr};
    hair::StatisticsOptions options_;
    std::optional<std::uint32_t> wisp_;
    std::map<const void*, int> wanted_; //!< consumer -> bit mask of wanted scopes
    //! wisp id -> (strands stamp, its head penetration measured on those strands)
    std::map<std::uint32_t, std::pair<std::uint64_t, hair::HeadPenetration>> penetration_;
    QTimer timer_;

    bool wisp_dirty_{true};
    std::shared_ptr<const hair::WispStatistics> wisp_stats_;
    QString wisp_error_;
    double wisp_ms_{0.0};

    bool style_dirty_{true};
    std::uint64_t style_serial_{0}; //!< of the last snapshot taken
    std::uint64_t style_shown_{0};  //!< serial of the figures held
    QFutureWatcher<StyleResult> watcher_;
    //! The last snapshot, reused for the next one once the worker has let go of it (its strand
    //! buffers keep their capacity: a copy into them faults in no new pages).
    std::shared_ptr<StyleSnapshot> snapshot_buffer_;
    std::shared_ptr<const hair::StyleStatistics> style_stats_;
    QString style_error_;
    double style_snapshot_ms_{0.0};
    double style_compute_ms_{0.0};
    int style_wisps_measured_{0};
};
