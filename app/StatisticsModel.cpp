#include "StatisticsModel.h"

#include <chrono>
#include <exception>
#include <utility>

#include <QFile>
#include <QtConcurrent/QtConcurrentRun>

#include "ReferenceHair.h"
#include "StyleSession.h"
#include "hair/base/build_info.h"
#include "hair/base/errors.h"
#include "hair/head/head.h"
#include "hair/analysis/statistics_export.h"
#include "hair/style/style_document.h"
#include "hair/style/style_json.h"
#include "hair/experiments/provenance_embedding.h"

namespace {

constexpr int bitOf(StatisticsModel::Scope scope)
{
    switch (scope)
    {
    case StatisticsModel::Scope::Wisp:
        return 1;
    case StatisticsModel::Scope::Style:
        return 2;
    case StatisticsModel::Scope::Reference:
        return 4;
    }
    return 0;
}

double msSince(std::chrono::steady_clock::time_point t0)
{
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace

//! What the worker computes the style's figures from: copies, so the session may change meanwhile.
struct StatisticsModel::StyleSnapshot
{
    std::shared_ptr<const hair::Head> head;
    hair::StyleDocument doc;
    hair::HairStrands strands;
    hair::StatisticsOptions options;
    //! Each wisp's StyleSession::strandsStamp when the strands were copied, and the head
    //! penetration already measured for those very strands (StatisticsModel::penetration_).
    std::map<std::uint32_t, std::uint64_t> stamps;
    std::map<std::uint32_t, hair::HeadPenetration> known;
};

StatisticsModel::StatisticsModel(StyleSession* session, QObject* parent)
    : QObject(parent), session_(session)
{
    timer_.setSingleShot(true);
    timer_.setInterval(150);
    connect(&timer_, &QTimer::timeout, this, &StatisticsModel::onTimeout_);
    connect(&watcher_, &QFutureWatcher<StyleResult>::finished, this, [this] {
        adoptStyle_(watcher_.result());
        // Changes that came in meanwhile and whose timer has already fired.
        if (style_dirty_ && isWanted(Scope::Style) && !timer_.isActive())
            startStyle_();
    });

    connect(session_, &StyleSession::documentReset, this, [this] {
        // Another document: what is held, or still being computed, is of the old one.
        wisp_.reset();
        wisp_stats_.reset();
        wisp_error_ = tr("No wisp is selected.");
        style_stats_.reset();
        style_error_.clear();
        style_shown_ = style_serial_;
        wispTouched_(0);
        styleTouched_();
        emit wispStatisticsChanged();
        emit styleStatisticsChanged();
        emit referenceStatisticsChanged();
    });
    connect(session_, &StyleSession::wispAdded, this, [this](std::uint32_t) { styleTouched_(); });
    connect(session_, &StyleSession::wispRemoved, this, [this](std::uint32_t id) {
        if (wisp_ == id)
            setWisp(std::nullopt);
        styleTouched_();
    });
    connect(session_, &StyleSession::wispChanged, this, [this](std::uint32_t id) {
        wispTouched_(id);
        styleTouched_();
    });
    connect(session_, &StyleSession::strandsChanged, this, [this](std::uint32_t id) {
        wispTouched_(id);
        styleTouched_();
    });
    connect(session_, &StyleSession::defaultsChanged, this, [this] { styleTouched_(); });
}

StatisticsModel::~StatisticsModel()
{
    // The worker holds only its snapshot; waiting keeps the shutdown orderly.
    watcher_.waitForFinished();
}

void StatisticsModel::setWisp(std::optional<std::uint32_t> id)
{
    if (id == wisp_ && !wisp_dirty_)
        return;
    wisp_ = id;
    wisp_dirty_ = true;
    if (isWanted(Scope::Wisp))
        computeWisp_();
}

void StatisticsModel::setWanted(const void* consumer, Scope scope, bool on)
{
    int& mask = wanted_[consumer];
    mask = on ? (mask | bitOf(scope)) : (mask & ~bitOf(scope));
    if (mask == 0)
        wanted_.erase(consumer);
    if (!on)
    {
        if (!isWanted(Scope::Style))
            snapshot_buffer_.reset(); // a copy of every strand: not kept for nobody
        return;
    }
    if (scope == Scope::Reference && reference_)
        reference_->requestStatistics(options_);
    if (scope == Scope::Wisp && wisp_dirty_)
        computeWisp_();
    if (scope == Scope::Style && style_dirty_ && !watcher_.isRunning())
        startStyle_();
}

bool StatisticsModel::isWanted(Scope scope) const
{
    for (const auto& [consumer, mask] : wanted_)
        if (mask & bitOf(scope))
            return true;
    return false;
}

QString StatisticsModel::error(Scope scope) const
{
    switch (scope)
    {
    case Scope::Wisp:
        return wisp_error_;
    case Scope::Style:
        return style_error_;
    case Scope::Reference:
        if (!reference_ || !reference_->isLoaded())
            return tr("No reference hair is loaded (File > Import Reference Hair...).");
        return reference_->statisticsError();
    }
    return {};
}

void StatisticsModel::setReference(ReferenceHair* reference)
{
    if (reference_)
        disconnect(reference_, nullptr, this, nullptr);
    reference_ = reference;
    if (reference_)
        connect(reference_, &ReferenceHair::statisticsChanged, this, [this] {
            if (isWanted(Scope::Reference))
                reference_->requestStatistics(options_);
            emit referenceStatisticsChanged();
        });
    emit referenceStatisticsChanged();
}

std::shared_ptr<const hair::ReferenceStatistics> StatisticsModel::referenceStatistics() const
{
    if (!reference_ || !reference_->isLoaded())
        return nullptr;
    return reference_->statistics();
}

bool StatisticsModel::isCurrent(Scope scope) const
{
    if (scope == Scope::Reference)
        return true; // computed when asked for
    if (scope == Scope::Wisp)
        return !wisp_dirty_;
    return !style_dirty_ && !watcher_.isRunning() && style_shown_ == style_serial_;
}

void StatisticsModel::wispTouched_(std::uint32_t id)
{
    if (wisp_ && *wisp_ != id)
        return;
    wisp_dirty_ = true;
    timer_.start();
}

void StatisticsModel::styleTouched_()
{
    style_dirty_ = true;
    timer_.start();
}

void StatisticsModel::onTimeout_()
{
    if (wisp_dirty_ && isWanted(Scope::Wisp))
        computeWisp_();
    if (style_dirty_ && isWanted(Scope::Style) && !watcher_.isRunning())
        startStyle_();
}

void StatisticsModel::computeWisp_()
{
    wisp_dirty_ = false;
    wisp_stats_.reset();
    wisp_error_.clear();
    if (!wisp_ || !session_->hasHead() || !session_->wisp(*wisp_))
        wisp_error_ = tr("No wisp is selected.");
    else
    {
        const auto t0 = std::chrono::steady_clock::now();
        try
        {
            wisp_stats_ = std::make_shared<const hair::WispStatistics>(
                hair::wisp_statistics(session_->document(), session_->head(),
                                      session_->strands(*wisp_), *wisp_, options_));
        }
        catch (const std::exception& e)
        {
            wisp_error_ = tr("The statistics of this wisp could not be computed: %1")
                              .arg(QString::fromUtf8(e.what()));
        }
        wisp_ms_ = msSince(t0);
    }
    emit wispStatisticsChanged();
}

std::shared_ptr<const StatisticsModel::StyleSnapshot> StatisticsModel::snapshot_()
{
    style_dirty_ = false;
    ++style_serial_;
    if (!session_->hasHead())
        return nullptr;
    const auto t0 = std::chrono::steady_clock::now();
    // use_count 1: the worker is done with it (a stale 2 only costs a fresh buffer).
    if (!snapshot_buffer_ || snapshot_buffer_.use_count() != 1)
        snapshot_buffer_ = std::make_shared<StyleSnapshot>();
    const std::shared_ptr<StyleSnapshot>& snapshot = snapshot_buffer_;
    snapshot->head = session_->sharedHead();
    snapshot->doc = session_->document();
    snapshot->options = options_;
    snapshot->stamps.clear();
    snapshot->known.clear();
    for (const hair::Wisp& w : snapshot->doc.wisps)
    {
        const std::uint64_t stamp = session_->strandsStamp(w.id);
        snapshot->stamps[w.id] = stamp;
        if (const auto it = penetration_.find(w.id);
            stamp != 0 && it != penetration_.end() && it->second.first == stamp)
            snapshot->known[w.id] = it->second.second;
    }
    try
    {
        session_->styleStrands(snapshot->strands);
    }
    catch (const std::exception&)
    {
        // Left empty: style_statistics then names the wisp whose strands are missing.
        snapshot->strands.clear();
    }
    style_snapshot_ms_ = msSince(t0);
    return snapshot;
}

StatisticsModel::StyleResult
StatisticsModel::computeStyle_(const std::shared_ptr<const StyleSnapshot>& snapshot,
                               std::uint64_t serial)
{
    StyleResult result;
    result.serial = serial;
    if (!snapshot)
    {
        result.error = tr("No head is loaded.");
        return result;
    }
    result.stamps = snapshot->stamps;
    const auto t0 = std::chrono::steady_clock::now();
    try
    {
        const auto known = [&snapshot](std::uint32_t id) -> std::optional<hair::HeadPenetration> {
            const auto it = snapshot->known.find(id);
            return it == snapshot->known.end() ? std::nullopt : std::optional(it->second);
        };
        result.stats = std::make_shared<const hair::StyleStatistics>(hair::style_statistics(
            snapshot->doc, *snapshot->head, snapshot->strands, snapshot->options, known));
        if (result.stats->head_collision)
            result.measured = static_cast<int>(snapshot->doc.wisps.size() - snapshot->known.size());
    }
    catch (const std::exception& e)
    {
        result.error = tr("The statistics of the style could not be computed: %1")
                           .arg(QString::fromUtf8(e.what()));
    }
    result.ms = msSince(t0);
    return result;
}

void StatisticsModel::startStyle_()
{
    const std::shared_ptr<const StyleSnapshot> snapshot = snapshot_();
    const std::uint64_t serial = style_serial_;
    watcher_.setFuture(
        QtConcurrent::run([snapshot, serial] { return computeStyle_(snapshot, serial); }));
}

void StatisticsModel::adoptStyle_(StyleResult result)
{
    // Each wisp's measured penetration, by the stamp of the strands it was measured on: the next
    // computation measures only the wisps regenerated since (even when this result is stale).
    if (result.stats && result.stats->head_collision)
    {
        penetration_.clear();
        for (const hair::WispStatistics& w : result.stats->wisps)
            if (const auto it = result.stamps.find(w.wisp_id);
                it != result.stamps.end() && it->second != 0)
                penetration_[w.wisp_id] = {it->second, w.head};
    }
    if (result.serial <= style_shown_)
        return; // older than what is held (updateNow computed past it)
    style_shown_ = result.serial;
    style_stats_ = std::move(result.stats);
    style_error_ = std::move(result.error);
    style_compute_ms_ = result.ms;
    style_wisps_measured_ = result.measured;
    emit styleStatisticsChanged();
}

void StatisticsModel::updateNow(std::optional<Scope> also)
{
    if ((isWanted(Scope::Reference) || also == Scope::Reference) && reference_ &&
        reference_->isLoaded())
        reference_->statisticsNow(options_);
    if ((isWanted(Scope::Wisp) || also == Scope::Wisp) && wisp_dirty_)
        computeWisp_();
    if ((isWanted(Scope::Style) || also == Scope::Style) && !isCurrent(Scope::Style))
    {
        if (watcher_.isRunning() && !style_dirty_)
        {
            // The running computation is of the session as it is: wait for it.
            watcher_.waitForFinished();
            adoptStyle_(watcher_.result());
        }
        else
        {
            const std::shared_ptr<const StyleSnapshot> snapshot = snapshot_();
            adoptStyle_(computeStyle_(snapshot, style_serial_));
        }
    }
    if (!wisp_dirty_ && !style_dirty_)
        timer_.stop();
}

std::optional<hair::Provenance> StatisticsModel::styleRecord(const QString& path,
                                                             QString* why) const
{
    const auto fail = [why](const QString& reason) {
        if (why)
            *why = reason;
        return std::nullopt;
    };
    const QString style = session_->filePath();
    if (style.isEmpty())
        return fail(tr("the style has never been saved; save it and export again"));
    if (session_->isDirty())
        return fail(tr("the style has unsaved changes; save it and export again"));
    if (!session_->hasHead() || session_->head().source_path().empty())
        return fail(tr("the head was not loaded from a file"));
    if (session_->isPreviewing())
        return fail(tr("the strands are a preview; turn the preview off and export again"));
    const hair::Head& head = session_->head();
    const hair::StyleDocument& doc = session_->document();
    if (doc.scalp.empty() && head.scalp_source() == hair::ScalpSource::Explicit)
        return fail(tr("the head's scalp is not its file's own"));
    const std::string file = QFile::encodeName(style).toStdString();
    try
    {
        // The file must hold this very document (it may have changed on disk since).
        if (hair::load_style(file) != doc)
            return fail(
                tr("%1 no longer holds the style shown; save it and export again").arg(style));
        return hair::statistics_provenance(
            hair::ProgramInfo{"hairgen", hair::build_version(), hair::build_git_commit()},
            hair::InputFile{file, hair::sha256_file(file)},
            hair::InputFile{head.source_path(), head.content_hash()}, head.units(), std::nullopt,
            doc.seed, std::nullopt,
            hair::StatisticsSettings{options_.bins, options_.min_expected,
                                     options_.off_scalp_tolerance_cm},
            0, QFile::encodeName(path).toStdString());
    }
    catch (const std::exception& e)
    {
        return fail(tr("%1 cannot be read again: %2").arg(style, QString::fromUtf8(e.what())));
    }
}

QString StatisticsModel::writeCsv(Scope scope, const QString& path, QString* note)
{
    updateNow(scope);
    const std::string file = QFile::encodeName(path).toStdString();
    try
    {
        if (scope == Scope::Reference)
        {
            if (!reference_ || !reference_->isLoaded())
                return error(Scope::Reference);
            const QString failure = reference_->writeStatisticsCsv(path, options_);
            if (failure.isEmpty())
            {
                // An old sidecar would describe another file.
                QFile::remove(QString::fromStdString(hair::provenance_sidecar_path(file)));
                if (note)
                    *note = tr("No provenance record: the figures of imported hair are not "
                               "reproduced by a hairgen command.");
            }
            return failure;
        }
        std::optional<hair::Provenance> record;
        QString why = tr("a wisp's table has none (hairgen writes the statistics of whole styles)");
        if (scope == Scope::Wisp)
        {
            if (!wisp_stats_)
                return wisp_error_;
            hair::write_wisp_statistics_csv(*wisp_stats_, file);
        }
        else
        {
            if (!style_stats_)
                return style_error_;
            record = styleRecord(path, &why);
            hair::write_statistics(*style_stats_, file, record ? &*record : nullptr);
        }
        if (!record)
            QFile::remove(QString::fromStdString(hair::provenance_sidecar_path(file)));
        if (note)
            *note = record ? QString() : tr("No provenance record: %1.").arg(why);
    }
    catch (const std::exception& e)
    {
        return tr("Could not write the statistics to %1: %2")
            .arg(path, QString::fromUtf8(e.what()));
    }
    return {};
}
