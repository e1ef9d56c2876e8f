#include "ReferenceHair.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <utility>

#include <QFile>
#include <QFileInfo>
#include <QtConcurrent/QtConcurrentRun>

#include "StyleSession.h"
#include "hair/base/build_info.h"
#include "hair/analysis/comparison_export.h"
#include "hair/analysis/statistics_export.h"
#include "hair/experiments/provenance.h"
#include "hair/experiments/provenance_embedding.h"
#include "hair/base/errors.h"
#include "hair/head/head.h"

namespace {

std::string localPath(const QString& path)
{
    return QFile::encodeName(path).toStdString();
}

} // namespace

ReferenceHair::ReferenceHair(StyleSession* session, QObject* parent)
    : QObject(parent), session_(session)
{
    // The head may change its unit (and its scalp): convert again; the style's edits make the
    // comparison out of date (preview on/off does not: comparisons generate the whole style).
    connect(session_, &StyleSession::documentReset, this, [this] {
        comparisonStale_();
        realign_();
    });
    for (auto signal :
         {&StyleSession::wispAdded, &StyleSession::wispRemoved, &StyleSession::wispChanged})
        connect(session_, signal, this, [this](std::uint32_t) { comparisonStale_(); });
    connect(session_, &StyleSession::defaultsChanged, this, [this] { comparisonStale_(); });
    connect(&watcher_, &QFutureWatcher<StatsResult>::finished, this, [this] {
        adoptStatistics_(watcher_.result());
        if (const auto options = std::exchange(pending_, std::nullopt))
            requestStatistics(*options);
    });
}

ReferenceHair::~ReferenceHair()
{
    watcher_.waitForFinished();
}

hair::ImportedHair ReferenceHair::read(const QString& path)
{
    return hair::read_hair(localPath(path));
}

std::optional<hair::LengthUnit> ReferenceHair::sourceUnits() const
{
    if (alignment_.declaredUnits)
        return alignment_.declaredUnits;
    return raw_ ? raw_->units : std::nullopt;
}

std::shared_ptr<const hair::HairStrands> ReferenceHair::align_(const Alignment& alignment) const
{
    // The steps of hair::read_hair with target_units (hair_import.cpp), then hairgen compare's
    // transform_strands: the same float32 roundings, so the same bytes.
    hair::check_similarity(alignment.transform);
    auto strands = std::make_shared<hair::HairStrands>(raw_->strands);
    const std::optional<hair::LengthUnit> source =
        alignment.declaredUnits ? alignment.declaredUnits : raw_->units;
    if (source && session_->hasHead())
    {
        const hair::SimilarityTransform conversion =
            hair::unit_conversion(*source, session_->head().units());
        if (!conversion.is_identity())
            hair::transform_strands(*strands, conversion);
    }
    if (!alignment.transform.is_identity())
        hair::transform_strands(*strands, alignment.transform);
    return strands;
}

void ReferenceHair::adopt(const QString& path, hair::ImportedHair raw, const Alignment& alignment)
{
    auto previous = std::move(raw_);
    raw_ = std::make_shared<const hair::ImportedHair>(std::move(raw));
    std::shared_ptr<const hair::HairStrands> aligned;
    try
    {
        aligned = align_(alignment);
    }
    catch (...)
    {
        raw_ = std::move(previous);
        throw;
    }
    path_ = path;
    alignment_ = alignment;
    aligned_ = std::move(aligned);
    dropStatistics_();
    comparisonStale_();
    emit changed();
}

void ReferenceHair::clear()
{
    if (!raw_)
        return;
    raw_.reset();
    aligned_.reset();
    dropStatistics_();
    path_.clear();
    alignment_ = {};
    comparison_.reset();
    comparisonCurrent_ = false;
    fit_.reset();
    fitCurrent_ = false;
    emit changed();
    emit comparisonChanged();
}

void ReferenceHair::setAlignment(const Alignment& alignment)
{
    if (!raw_)
        return;
    const hair::SimilarityTransform& a = alignment.transform;
    const hair::SimilarityTransform& b = alignment_.transform;
    if (alignment.declaredUnits == alignment_.declaredUnits && a.scale == b.scale &&
        a.rotation == b.rotation && a.translation == b.translation)
        return;                   // nothing moves: the figures and the comparison stay
    aligned_ = align_(alignment); // throws before anything changes
    alignment_ = alignment;
    dropStatistics_();
    comparisonStale_();
    emit changed();
}

void ReferenceHair::realign_()
{
    if (!raw_)
        return;
    try
    {
        aligned_ = align_(alignment_);
    }
    catch (const std::exception&)
    {
        // A unit conversion that leaves float32's range on the new head: keep the alignment, draw
        // the file as it is.
        alignment_.transform = {};
        aligned_ = align_(alignment_);
    }
    dropStatistics_();
    emit changed();
}

ReferenceHair::StatsResult
ReferenceHair::runStatistics_(std::shared_ptr<const hair::HairStrands> strands,
                              std::shared_ptr<const hair::Head> head,
                              hair::StatisticsOptions options, std::uint64_t serial)
{
    StatsResult result;
    result.serial = serial;
    const auto t0 = std::chrono::steady_clock::now();
    try
    {
        result.stats = std::make_shared<const hair::ReferenceStatistics>(
            hair::reference_statistics(*strands, *head, options));
    }
    catch (const std::exception& e)
    {
        result.error = tr("The statistics of the reference hair could not be computed: %1")
                           .arg(QString::fromUtf8(e.what()));
    }
    result.ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return result;
}

void ReferenceHair::adoptStatistics_(StatsResult result)
{
    if (result.serial != serial_ || result.serial == statsSerial_)
        return; // of a reference (or head) that has changed since, or already held
    statsSerial_ = result.serial;
    stats_ = std::move(result.stats);
    statsError_ = std::move(result.error);
    statsMs_ = result.ms;
    emit statisticsChanged();
}

void ReferenceHair::dropStatistics_()
{
    ++serial_;
    stats_.reset();
    statsError_.clear();
    emit statisticsChanged();
}

void ReferenceHair::requestStatistics(const hair::StatisticsOptions& options)
{
    if (!aligned_ || !session_->hasHead() || statsSerial_ == serial_)
        return;
    if (watcher_.isRunning())
    {
        if (runningSerial_ == serial_)
            return;
        // An older computation: its result is dropped; the next one starts when it is done.
        pending_ = options;
        return;
    }
    runningSerial_ = serial_;
    watcher_.setFuture(QtConcurrent::run(&ReferenceHair::runStatistics_, aligned_,
                                         session_->sharedHead(), options, serial_));
}

std::shared_ptr<const hair::ReferenceStatistics>
ReferenceHair::statisticsNow(const hair::StatisticsOptions& options)
{
    if (!aligned_)
    {
        statsError_ = tr("No reference hair is loaded (File > Import Reference Hair...).");
        return nullptr;
    }
    if (!session_->hasHead())
    {
        statsError_ = tr("No head is loaded.");
        return nullptr;
    }
    if (statsSerial_ == serial_)
        return stats_;
    if (watcher_.isRunning() && runningSerial_ == serial_)
    {
        watcher_.waitForFinished();
        adoptStatistics_(watcher_.result());
    }
    else
        adoptStatistics_(runStatistics_(aligned_, session_->sharedHead(), options, serial_));
    return stats_;
}

QString ReferenceHair::writeStatisticsCsv(const QString& path,
                                          const hair::StatisticsOptions& options)
{
    const auto stats = statisticsNow(options);
    if (!stats)
        return statsError_;
    if (!path.endsWith(".csv", Qt::CaseInsensitive))
        return tr("Could not write %1: the statistics of reference hair are written as .csv")
            .arg(path);
    try
    {
        hair::write_reference_statistics_csv(*stats, localPath(path));
    }
    catch (const std::exception& e)
    {
        return tr("Could not write the statistics to %1: %2")
            .arg(path, QString::fromUtf8(e.what()));
    }
    return {};
}

hair::ComparedSource ReferenceHair::source() const
{
    hair::ComparedSource src;
    if (!raw_)
        return src;
    src.kind = "hair";
    src.path = localPath(path_);
    src.format = hair::hair_file_format_name(raw_->format);
    src.file_units = alignment_.declaredUnits;
    src.transform = alignment_.transform;
    try
    {
        src.sha256 = hair::sha256_file(src.path);
    }
    catch (const std::exception&)
    {
        src.sha256.clear(); // moved or deleted since it was read
    }
    return src;
}

hair::ComparedSource ReferenceHair::styleSource() const
{
    hair::ComparedSource src;
    src.kind = "style";
    src.format = "style";
    src.seed = session_->document().seed;
    src.preview = 1.0;
    // The file describes the strands only while the document is as saved.
    if (!session_->filePath().isEmpty() && !session_->isDirty())
    {
        src.path = localPath(session_->filePath());
        try
        {
            src.sha256 = hair::sha256_file(src.path);
        }
        catch (const std::exception&)
        {
            src.sha256.clear();
        }
    }
    return src;
}

void ReferenceHair::setComparison(std::shared_ptr<const hair::HairComparison> comparison,
                                  hair::ComparisonSources sources)
{
    comparison_ = std::move(comparison);
    sources_ = std::move(sources);
    comparisonCurrent_ = comparison_ != nullptr;
    emit comparisonChanged();
}

void ReferenceHair::setFit(std::shared_ptr<const Fit> fit)
{
    fit_ = std::move(fit);
    fitCurrent_ = fit_ != nullptr;
    emit comparisonChanged();
}

void ReferenceHair::comparisonStale_()
{
    const bool wasCurrent = (comparison_ && comparisonCurrent_) || (fit_ && fitCurrent_);
    comparisonCurrent_ = false;
    fitCurrent_ = false;
    if (wasCurrent)
        emit comparisonChanged();
}

QString ReferenceHair::writeComparison(const QString& path, QString* note) const
{
    if (!comparison_)
        return tr("There is no comparison to export: compare the style with the reference first.");
    const std::string file = localPath(path);
    try
    {
        // hairgen compare's record, when the sources can describe it: the style saved and
        // unchanged when it was compared, both files still there (their SHA-256 then), the head
        // from a file. Otherwise the file is written without one, and the note says why.
        std::optional<hair::Provenance> record;
        QString why;
        try
        {
            record = hair::comparison_provenance(
                hair::ProgramInfo{"hairgen", hair::build_version(), hair::build_git_commit()},
                sources_, comparison_->units, std::nullopt, comparison_->options, file);
        }
        catch (const hair::InvalidInputException& e)
        {
            why = QString::fromUtf8(e.what());
        }
        hair::write_comparison(*comparison_, sources_, file, record ? &*record : nullptr);
        if (!record)
            QFile::remove(QString::fromStdString(hair::provenance_sidecar_path(file)));
        if (note)
            *note = record ? QString() : tr("No provenance record: %1.").arg(why);
    }
    catch (const std::exception& e)
    {
        return tr("Could not write the comparison to %1: %2")
            .arg(path, QString::fromUtf8(e.what()));
    }
    return {};
}
