#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>

#include <QFutureWatcher>
#include <QObject>
#include <QString>

#include "hair/analysis/comparison_export.h"
#include "hair/analysis/hair_compare.h"
#include "hair/io/hair_import.h"
#include "hair/analysis/hair_statistics.h"
#include "hair/analysis/reference_statistics.h"
#include "hair/analysis/statistics_export.h"
#include "hair/fit/style_fit.h"
#include "hair/io/hair_transform.h"
#include "hair/base/units.h"

class StyleSession;
namespace hair {
class Head;
}

//! Reference hair shown over the head and compared with the style (File > Import Reference
//! Hair...): a hair file read with libhair in its own unit (`raw`), converted to the head's unit
//! (hair::unit_conversion from the file's unit, or the one declared for formats without one) and
//! aligned by a similarity transform, exactly as `hairgen compare --reference FILE
//! --reference-units U --reference-transform ...` does, so the same inputs give the same bytes.
//!
//! The reference is not part of the style: setting or changing it makes no undo step and does not
//! dirty the document; it is not saved and not remembered between runs. It stays across a new or
//! opened style (and is converted again to a new head's unit). Its statistics are computed on a
//! worker thread when asked for (requestStatistics; statisticsNow on the calling thread) and kept
//! until the reference, its alignment or the head changes; the last comparison is kept and marked
//! out of date when the style or the reference changes, as is the last fit.
class ReferenceHair : public QObject
{
    Q_OBJECT

public:
    //! How the file is placed on the head.
    struct Alignment
    {
        //! The file's unit when the format has none (or to override USD's metersPerUnit); none:
        //! the file's own, else the coordinates are taken as head units.
        std::optional<hair::LengthUnit> declaredUnits;
        //! Applied after the unit conversion, translation in head units.
        hair::SimilarityTransform transform;
    };

    explicit ReferenceHair(StyleSession* session, QObject* parent = nullptr);
    ~ReferenceHair() override;

    //! Reads `path` with hair::read_hair in the file's own unit (no conversion, no transform).
    //! Touches no shared state: for a worker thread.
    //! \throw what hair::read_hair throws (hair::HairError subclasses naming the file and fault).
    static hair::ImportedHair read(const QString& path);

    //! Makes `raw` (read from `path`) the reference, placed by `alignment`.
    //! \throw hair::InvalidInputException for a bad alignment (nothing changes then).
    void adopt(const QString& path, hair::ImportedHair raw, const Alignment& alignment);
    //! Removes the reference (File > Remove Reference Hair).
    void clear();
    bool isLoaded() const { return raw_ != nullptr; }

    QString path() const { return path_; }
    const hair::ImportedHair& raw() const { return *raw_; }
    const Alignment& alignment() const { return alignment_; }
    //! Changes the alignment (live from the alignment dialog).
    //! \throw hair::InvalidInputException for a bad transform (nothing changes then).
    void setAlignment(const Alignment& alignment);
    //! The unit the file's coordinates are taken in: declared, else the file's own, else none.
    std::optional<hair::LengthUnit> sourceUnits() const;

    //! The reference in the head's unit and frame; null when none is loaded.
    std::shared_ptr<const hair::HairStrands> strands() const { return aligned_; }

    //! The reference's figures (hair::reference_statistics on the head) held now: null while
    //! none are computed (isComputingStatistics),
    //! when no reference is loaded, or when they failed (statisticsError says why).
    std::shared_ptr<const hair::ReferenceStatistics> statistics() const { return stats_; }
    //! Starts computing the figures on a worker thread when they are out of date;
    //! statisticsChanged when they arrive.
    void requestStatistics(const hair::StatisticsOptions& options = {});
    bool isComputingStatistics() const { return watcher_.isRunning(); }
    //! The figures, brought up to date on this thread (a running computation is waited for).
    std::shared_ptr<const hair::ReferenceStatistics>
    statisticsNow(const hair::StatisticsOptions& options = {});
    QString statisticsError() const { return statsError_; }
    double statisticsMs() const { return statsMs_; }
    //! Writes hair::reference_statistics_csv atomically; empty on success, else the reason.
    QString writeStatisticsCsv(const QString& path, const hair::StatisticsOptions& options = {});

    //! Where the reference came from, as `hairgen compare` records set B.
    hair::ComparedSource source() const;
    //! Where the style (set A) came from: its file when saved and unmodified, else no path.
    hair::ComparedSource styleSource() const;

    //! The last comparison (null: none) and whether the style and the reference are still what
    //! it compared.
    std::shared_ptr<const hair::HairComparison> comparison() const { return comparison_; }
    bool isComparisonCurrent() const { return comparison_ && comparisonCurrent_; }
    const hair::ComparisonSources& comparisonSources() const { return sources_; }
    void setComparison(std::shared_ptr<const hair::HairComparison> comparison,
                       hair::ComparisonSources sources);
    //! hair::write_comparison of the last comparison (JSON or CSV by extension), with the
    //! provenance record `hairgen compare --out path` would write (hair::comparison_provenance)
    //! when the sources allow one: the style saved and unmodified when compared, the files still
    //! there. Then `hairgen reproduce` gives the same bytes. Without a record, `note` (if given)
    //! says why and an old sidecar beside a CSV is removed. Empty on success, else the reason in
    //! plain words.
    QString writeComparison(const QString& path, QString* note = nullptr) const;

    //! A fit of the style to this reference (Tools > Fit Wisps to Reference...): the options it
    //! ran with (without their progress callback) and its report.
    struct Fit
    {
        hair::FitOptions options;
        hair::FitReport report;
    };
    //! The last fit (null: none since the reference was loaded, moved or removed) and whether the
    //! style is still the one it made.
    std::shared_ptr<const Fit> lastFit() const { return fit_; }
    bool isFitCurrent() const { return fit_ && fitCurrent_; }
    //! Keeps `fit` as the last fit, current (call it once the fitted style is the document).
    void setFit(std::shared_ptr<const Fit> fit);

signals:
    //! The reference was loaded, removed or moved (strands() changed).
    void changed();
    //! A comparison arrived, or the one held went out of date.
    void comparisonChanged();
    //! New figures (or a failure) arrived, or the held ones were dropped.
    void statisticsChanged();

private:
    //! Converts and transforms raw_ into a new aligned set; throws, changing nothing, when bad.
    std::shared_ptr<const hair::HairStrands> align_(const Alignment& alignment) const;
    void realign_();
    void comparisonStale_();
    void dropStatistics_();
    struct StatsResult
    {
        std::uint64_t serial{0};
        std::shared_ptr<const hair::ReferenceStatistics> stats;
        QString error;
        double ms{0.0};
    };
    static StatsResult runStatistics_(std::shared_ptr<const hair::HairStrands> strands,
                                      std::shared_ptr<const hair::Head> head,
                                      hair::StatisticsOptions options, std::uint64_t serial);
    void adoptStatistics_(StatsResult result);

    StyleSession* session_;
    QString path_;
    std::shared_ptr<const hair::ImportedHair> raw_;
    Alignment alignment_;
    std::shared_ptr<const hair::HairStrands> aligned_;
    std::shared_ptr<const hair::ReferenceStatistics> stats_;
    std::uint64_t serial_{1};      //!< of the reference as it is now
    std::uint64_t statsSerial_{0}; //!< of the figures (or error) held
    std::uint64_t runningSerial_{0};
    std::optional<hair::StatisticsOptions> pending_;
    QFutureWatcher<StatsResult> watcher_;
    QString statsError_;
    double statsMs_{0.0};
    std::shared_ptr<const hair::HairComparison> comparison_;
    hair::ComparisonSources sources_;
    bool comparisonCurrent_{false};
    std::shared_ptr<const Fit> fit_;
    bool fitCurrent_{false};
};
