#include "StyleSession.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>
#include <cmath>
#include <filesystem>
#include <system_error>
#include <utility>

#include <QFileInfo>

#include "DocumentEditCommand.h"
#include "hair/base/errors.h"
#include "hair/style/style_editing.h"
#include "hair/generation/wisp_generator.h"
#include "hair/style/style_json.h"

namespace fs = std::filesystem;

namespace {

std::string toStd(const QString& s)
{
    return s.toUtf8().toStdString();
}

const hair::HairStrands& emptyStrands()
{
    static const hair::HairStrands empty;
    return empty;
}

hair::Wisp& wispOrThrow(hair::StyleDocument& doc, std::uint32_t id)
{
    hair::Wisp* w = doc.find_wisp(id);
    if (!w)
        throw hair::InvalidInputException("no wisp with id " + std::to_string(id));
    return *w;
}

void checkDefaults(const hair::StyleDefaults& d)
{
    hair::validate_params(d.params, "style defaults");
    if (!(d.new_wisp_length > 0.0 && d.new_wisp_length <= 1e9))
        throw hair::InvalidInputException(
            "style defaults: a new wisp's length must be in (0, 1e9]");
    if (d.new_wisp_control_points < 2 || d.new_wisp_control_points > 1000)
        throw hair::InvalidInputException(
            "style defaults: a new wisp needs between 2 and 1000 control points");
}

// The name a parameter change has in the Edit menu: the one field changed, when it is one.
QString paramsEditName(const hair::DistributionParams& a, const hair::DistributionParams& b)
{
    int changed = 0;
    QString name = QStringLiteral("Change Wisp Parameters");
    const auto field = [&](bool differs, const char* text) {
        if (differs)
        {
            ++changed;
            name = QString::fromLatin1(text);
        }
    };
    field(a.density != b.density, "Change Density");
    field(a.length_sd != b.length_sd, "Change Length Variation");
    field(a.max_offset != b.max_offset, "Change Initial Offset");
    field(a.offset_growth != b.offset_growth, "Change Offset Growth");
    field(a.shape_variation != b.shape_variation, "Change Shape Variation");
    field(a.samples_per_segment != b.samples_per_segment, "Change Samples per Segment");
    field(a.parameterization != b.parameterization, "Change Parameterisation");
    field(a.root_sampling != b.root_sampling, "Change Root Sampling");
    return changed == 1 ? name : QStringLiteral("Change Wisp Parameters");
}

bool sameFile(const fs::path& a, const fs::path& b)
{
    std::error_code ec;
    const bool same = fs::equivalent(a, b, ec);
    return !ec && same;
}

} // namespace

StyleSession::StyleSession(QObject* parent) : QObject(parent)
{
    // Signals carry wisp ids as std::uint32_t: queued connections and QSignalSpy need the name.
    qRegisterMetaType<std::uint32_t>("std::uint32_t");
    qRegisterMetaType<std::uint32_t>("uint32_t");
    connect(&undo_, &QUndoStack::cleanChanged, this,
            [this](bool clean) { emit dirtyChanged(!clean); });
    // Undo, redo or a jump in the history ends any drag: its next move is a new step.
    connect(&undo_, &QUndoStack::indexChanged, this, [this] {
        if (!pushing_)
            openDrag_.reset();
    });
}

StyleSession::~StyleSession() = default;

std::shared_ptr<hair::Head> StyleSession::loadDefaultHead()
{
    return std::make_shared<hair::Head>(
        hair::Head::load(HAIR_DATA_DIR "/mannequin_head.obj", hair::LengthUnit{"cm", 1.0}));
}

QString StyleSession::defaultStylePath()
{
    return QStringLiteral(HAIR_DATA_DIR "/styles/smooth_medium.json");
}

// --- documents ---

StyleSession::StrandsById StyleSession::generateAll_(const hair::StyleDocument& doc,
                                                     const hair::Head& head, double fraction,
                                                     const Progress& progress,
                                                     std::uint64_t memoryBudget)
{
    // One single-threaded generate_wisp per wisp, the wisps shared out over the cores. Measured
    // on the 394-wisp demo style (release, 2 cores): ~40 ms, against ~65 ms for generate_wisp
    // one wisp after another and ~110 ms for one generate_style split per wisp (its style-wide
    // buffers and the copy cost more than they save). Concurrent const use of the head is what
    // generate_style itself does (its plans are built in parallel).
    const std::size_t count = doc.wisps.size();
    std::vector<hair::HairStrands> out(count);
    std::atomic<std::size_t> next{0};
    std::atomic<bool> cancelled{false};
    std::exception_ptr failure;
    std::mutex failureMutex;

    // Progress is counted in strands (each wisp weighs its expected count, at least 1) and
    // reported under a mutex, so the caller's callback sees one call at a time.
    std::vector<double> weight(count, 1.0);
    double total = 0.0;
    if (progress)
        for (std::size_t i = 0; i < count; ++i)
        {
            try
            {
                weight[i] += fraction * hair::wisp_strand_count(doc.wisps[i], head, doc.seed);
            }
            catch (const hair::HairError&)
            {
                // A wisp that does not fit fails in generate_wisp below, with its message.
            }
            total += weight[i];
        }
    double done = 0.0;
    std::mutex progressMutex;
    const auto report = [&](double delta) {
        const std::lock_guard<std::mutex> lock(progressMutex);
        done += delta;
        if (!progress(std::min(1.0, done / total)))
            cancelled = true;
        return !cancelled.load();
    };

    const auto work = [&] {
        for (std::size_t i; !cancelled && (i = next++) < count;)
        {
            try
            {
                hair::GenerationOptions options;
                options.strand_fraction = fraction;
                options.threads = 1;
                options.memory_budget_bytes = memoryBudget;
                double reported = 0.0;
                if (progress)
                    options.progress = [&](double f) {
                        const double delta = f * weight[i] - reported;
                        reported = f * weight[i];
                        return report(delta);
                    };
                hair::generate_wisp(doc, doc.wisps[i].id, head, out[i], options);
            }
            catch (...)
            {
                const std::lock_guard<std::mutex> lock(failureMutex);
                if (!failure)
                    failure = std::current_exception();
                next = count;
            }
        }
    };
    const std::size_t workers =
        std::min<std::size_t>(std::max(1u, std::thread::hardware_concurrency()), count);
    std::vector<std::thread> pool;
    for (std::size_t k = 1; k < workers; ++k)
        pool.emplace_back(work);
    work();
    for (std::thread& t : pool)
        t.join();
    if (cancelled)
        throw hair::GenerationCancelled();
    if (failure)
        std::rethrow_exception(failure);

    std::map<std::uint32_t, hair::HairStrands> strands;
    for (std::size_t i = 0; i < count; ++i)
        strands.emplace(doc.wisps[i].id, std::move(out[i]));
    return strands;
}

void StyleSession::reset_(std::shared_ptr<hair::Head> head, hair::StyleDocument doc,
                          std::map<std::uint32_t, hair::HairStrands> strands, const QString& path,
                          double generationMs)
{
    undo_.clear();
    historyLost_ = false; // a pending clear of a lost history has nothing left to clear
    head_ = std::move(head);
    doc_ = std::move(doc);
    strands_ = std::move(strands);
    generations_.clear();
    previewed_.clear();
    for (const hair::Wisp& w : doc_.wisps)
    {
        generations_[w.id] = 1;
        if (previewing_)
            previewed_.insert(w.id);
    }
    hidden_.clear();
    openDrag_.reset();
    lastResetGenerationMs_ = generationMs;
    undo_.setClean();
    const bool pathChanged = filePath_ != path;
    filePath_ = path;
    emit documentReset();
    emit defaultsChanged();
    if (pathChanged)
        emit filePathChanged(filePath_);
}

void StyleSession::newStyle(std::shared_ptr<hair::Head> head)
{
    if (!head)
        throw hair::InvalidInputException("a new style needs a head");
    hair::StyleDocument doc = hair::edit::new_document(*head, "untitled");
    reset_(std::move(head), std::move(doc), {}, QString(), 0.0);
}

void StyleSession::openStyle(const QString& path, const QString& headPath)
{
    adoptStyle(loadStyle(path, headPath, fractionNow_(), {}, false, memoryBudget_));
}

StyleSession::LoadedStyle StyleSession::loadStyle(const QString& path, const QString& headPath,
                                                  double fraction, const Progress& progress,
                                                  bool acceptChangedHead,
                                                  std::uint64_t memoryBudget)
{
    const std::string stylePath = toStd(path);
    hair::StyleDocument doc = hair::load_style(stylePath);

    fs::path headFile = toStd(headPath);
    const bool relocated = !headFile.empty();
    if (headFile.empty() && !doc.head.path.empty())
    {
        headFile = doc.head.path;
        if (headFile.is_relative())
            headFile = fs::path(stylePath).parent_path() / headFile;
        std::error_code ec;
        if (!fs::exists(headFile, ec))
            throw HeadNotFound(stylePath + ": its head " + headFile.lexically_normal().string() +
                                   " was not found (moved, renamed or deleted?)",
                               QString::fromStdString(headFile.lexically_normal().string()));
    }
    if (headFile.empty())
        headFile = HAIR_DATA_DIR "/mannequin_head.obj";

    std::shared_ptr<hair::Head> head;
    try
    {
        head = std::make_shared<hair::Head>(hair::Head::load(headFile.string(), doc.units));
    }
    catch (const hair::HairError& e)
    {
        throw hair::DocumentException(stylePath + " on head " + headFile.string() + ": " +
                                      e.what());
    }

    bool headChanged = false;
    if (!doc.head.sha256.empty() && !head->content_hash().empty() &&
        doc.head.sha256 != head->content_hash())
    {
        if (!relocated && !acceptChangedHead)
            throw HeadChanged(stylePath + ": its head " + headFile.string() +
                                  " has changed since the style was made (its SHA-256 is " +
                                  head->content_hash() + ", the style recorded " + doc.head.sha256 +
                                  ")",
                              QString::fromStdString(headFile.string()));
        headChanged = true;
    }
    if (relocated || headChanged)
    {
        // The document now refers to the head in use; the wisps stay as they are.
        std::error_code ec;
        const fs::path absolute = fs::absolute(headFile, ec);
        const std::string newPath = (ec ? headFile : absolute).lexically_normal().string();
        headChanged =
            headChanged || newPath != doc.head.path || doc.head.sha256 != head->content_hash();
        doc.head.path = newPath;
        doc.head.sha256 = head->content_hash();
    }

    std::map<std::uint32_t, hair::HairStrands> strands;
    double ms = 0.0;
    try
    {
        hair::validate_against_head(doc, *head);
        if (!doc.scalp.empty() && doc.scalp != head->scalp_triangles())
            head->set_scalp(doc.scalp);
        // The wisps are generated one by one below, each within the budget: the whole style must
        // fit it too.
        hair::GenerationOptions whole;
        whole.strand_fraction = fraction;
        whole.memory_budget_bytes = memoryBudget;
        hair::check_memory_budget(hair::estimate_generation(doc, *head, whole), whole);
        const auto start = std::chrono::steady_clock::now();
        strands = generateAll_(doc, *head, fraction, progress, memoryBudget);
        ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                 .count();
    }
    catch (const hair::GenerationCancelled&)
    {
        throw;
    }
    catch (const hair::HairError& e)
    {
        // These messages name the field, not the files: say which style and head they concern.
        throw hair::DocumentException(stylePath + " on head " + headFile.string() + ": " +
                                      e.what());
    }
    LoadedStyle loaded{std::move(head), std::move(doc), std::move(strands), path, ms};
    loaded.headChanged = headChanged;
    return loaded;
}

void StyleSession::adoptRecovered(LoadedStyle loaded, const QString& originalPath)
{
    loaded.path = originalPath;
    adoptStyle(std::move(loaded));
    undo_.resetClean(); // no state of the history is the saved file
}

void StyleSession::adoptStyle(LoadedStyle loaded)
{
    if (!loaded.head)
        throw hair::InvalidInputException("a loaded style needs a head");
    const bool changed = loaded.headChanged;
    reset_(std::move(loaded.head), std::move(loaded.doc), std::move(loaded.strands), loaded.path,
           loaded.generationMs);
    if (changed)
        undo_.resetClean(); // the head reference differs from the file: save to keep it
}

void StyleSession::saveStyle(const QString& path)
{
    const fs::path file = toStd(path);
    hair::StyleDocument doc = doc_;
    if (head_ && !head_->source_path().empty())
    {
        fs::path recorded = doc.head.path;
        if (recorded.is_relative())
            recorded = file.parent_path() / recorded;
        if (doc.head.path.empty() || !sameFile(recorded, head_->source_path()))
        {
            std::error_code ec;
            const fs::path absolute = fs::absolute(head_->source_path(), ec);
            doc.head.path =
                (ec ? fs::path(head_->source_path()) : absolute).lexically_normal().string();
        }
    }
    hair::save_style(doc, file.string());
    doc_.head.path = doc.head.path;
    undo_.setClean();
    if (filePath_ != path)
    {
        filePath_ = path;
        emit filePathChanged(filePath_);
    }
}

void StyleSession::importHead(const QString& path, const hair::LengthUnit& units)
{
    newStyle(std::make_shared<hair::Head>(hair::Head::load(toStd(path), units)));
}

QString StyleSession::displayName() const
{
    return filePath_.isEmpty() ? QStringLiteral("untitled") : QFileInfo(filePath_).fileName();
}

bool StyleSession::isDirty() const
{
    return !undo_.isClean();
}

// --- generated strands ---

const hair::HairStrands& StyleSession::strands(std::uint32_t wispId) const
{
    const auto it = strands_.find(wispId);
    return it == strands_.end() ? emptyStrands() : it->second;
}

std::size_t StyleSession::totalStrandCount() const
{
    std::size_t total = 0;
    for (const auto& [id, s] : strands_)
        total += s.strand_count();
    return total;
}

hair::HairStrands StyleSession::styleStrands() const
{
    hair::HairStrands all;
    styleStrands(all);
    return all;
}

void StyleSession::styleStrands(hair::HairStrands& all) const
{
    all.clear();
    std::size_t points = 0, count = 0;
    for (const auto& [id, s] : strands_)
    {
        points += s.points.size();
        count += s.strand_count();
    }
    all.points.reserve(points);
    all.strand_offsets.reserve(count + 1);
    all.lengths.reserve(count);
    for (const hair::Wisp& w : doc_.wisps)
        if (const auto it = strands_.find(w.id); it != strands_.end())
            hair::append_strands(all, it->second);
}

double StyleSession::achievedDensity(std::uint32_t wispId) const
{
    const hair::HairStrands& s = strands(wispId);
    if (s.wisps.empty() || !(s.wisps.front().area_cm2 > 0.0))
        return 0.0;
    return s.wisps.front().strand_count / s.wisps.front().area_cm2;
}

std::uint64_t StyleSession::generationCount(std::uint32_t wispId) const
{
    const auto it = generations_.find(wispId);
    return it == generations_.end() ? 0 : it->second;
}

void StyleSession::setPreviewFraction(double fraction)
{
    if (!(fraction > 0.0))
        fraction = 1e-3;
    previewFraction_ = std::min(fraction, 1.0);
}

void StyleSession::setPreviewing(bool on)
{
    if (previewing_ == on)
        return;
    previewing_ = on;
    if (on)
        return; // wisps switch to the preview fraction as edits touch them
    const std::set<std::uint32_t> touched = std::move(previewed_);
    previewed_.clear();
    for (std::uint32_t id : touched)
        if (doc_.find_wisp(id))
        {
            regenerate_(id);
            emit strandsChanged(id);
        }
}

void StyleSession::generateInto_(const hair::StyleDocument& doc, std::uint32_t id,
                                 hair::HairStrands& out, bool budgetInFull)
{
    if (!spare_.empty())
    {
        out = std::move(spare_.back());
        spare_.pop_back();
    }
    hair::GenerationOptions options;
    options.strand_fraction = fractionNow_();
    options.memory_budget_bytes = memoryBudget_;
    options.budget_in_full = budgetInFull;
    hair::generate_wisp(doc, id, *head_, out, options);
}

void StyleSession::recycle_(hair::HairStrands&& strands) noexcept
{
    // Two spares cover a drag (the wisp's old strands come back as the next step's buffer).
    if (spare_.size() >= 2 || strands.points.capacity() == 0)
        return;
    try
    {
        spare_.push_back(std::move(strands));
    }
    catch (...)
    {
        // No room to keep it: it is freed instead.
    }
}

void StyleSession::regenerate_(std::uint32_t id)
{
    hair::HairStrands fresh;
    try
    {
        generateInto_(doc_, id, fresh);
        std::swap(strands_[id], fresh);
        recycle_(std::move(fresh));
    }
    catch (const std::exception& e)
    {
        // The edit was generated when it was made; this is the full generation after a preview
        // (or memory running out). The wisp stays in the document, without strands.
        if (auto it = strands_.find(id); it != strands_.end())
            it->second.clear();
        report_(tr("The strands of wisp %1 could not be generated: %2")
                    .arg(id)
                    .arg(QString::fromStdString(e.what())));
    }
    ++generations_[id];
    if (previewing_)
        previewed_.insert(id);
    else
        previewed_.erase(id);
}

StyleSession::StrandsById StyleSession::generateEveryWisp_(const hair::StyleDocument& doc,
                                                           bool cancellable)
{
    StrandsById strands;
    bool failed = false;
    const hair::Head& head = *head_;
    const double fraction = fractionNow_();
    const std::uint64_t memoryBudget = memoryBudget_;
    const auto work = [&](const Progress& progress) {
        try
        {
            strands = generateAll_(doc, head, fraction, progress, memoryBudget);
        }
        catch (const hair::GenerationCancelled&)
        {
            if (cancellable)
                throw;
            failed = true; // not offered, but a runner may still report one: regenerate in place
        }
        catch (const std::exception&)
        {
            failed = true;
        }
    };
    const QString label = tr("Regenerating every wisp of %1...").arg(displayName());
    if (runner_)
    {
        // A runner that gives up although no cancel was offered (its dialog closed) is a failure
        // like any other: the caller generates in place.
        if (!runner_(label, cancellable, work))
        {
            if (cancellable)
                throw hair::GenerationCancelled();
            failed = true;
        }
    }
    else
        work({});
    if (failed)
        strands.clear();
    return strands;
}

void StyleSession::report_(const QString& message) noexcept
{
    try
    {
        emit errorOccurred(message);
    }
    catch (...)
    {
        // A view that fails to show an error has nothing better to be told.
    }
}

void StyleSession::loseHistory_() noexcept
{
    if (historyLost_)
        return;
    historyLost_ = true;
    report_(tr("An undo step could not be applied, so the undo history no longer matches the "
               "document and has been cleared. The document is kept as it is now; save it to "
               "keep it."));
    // Not now: QUndoStack is inside this command's undo() or redo() and would delete it.
    const auto clear = [this](const auto& self) -> void {
        if (!historyLost_)
            return;
        if (busy_ > 0) // a nested event loop inside an undo or redo: later
        {
            QMetaObject::invokeMethod(
                this, [this, self] { self(self); }, Qt::QueuedConnection);
            return;
        }
        undo_.clear();
        undo_.resetClean(); // no state of the (empty) history is the saved file
        historyLost_ = false;
        openDrag_.reset();
    };
    try
    {
        QMetaObject::invokeMethod(
            this, [this, clear] { clear(clear); }, Qt::QueuedConnection);
    }
    catch (...)
    {
        // Out of memory even for this: the undo steps stay; the message above has been shown.
    }
}

// --- edits ---

template <class Edit>
bool StyleSession::apply_(const QString& name, Edit&& edit, const std::optional<MoveKey>& move,
                          StrandsById prepared)
{
    if (!head_)
    {
        report_(tr("Could not %1: no head is loaded.").arg(name.toLower()));
        return false;
    }
    if (!move)
        openDrag_.reset(); // any other edit ends a drag

    // Everything that can fail, before anything changes: the edit on a copy, the delta, and the
    // strands of the wisps it changes (the push only adopts them).
    std::unique_ptr<DocumentEditCommand> command;
    try
    {
        hair::StyleDocument after = doc_;
        edit(after);
        DocumentDelta delta = DocumentDelta::between(doc_, after);
        if (!delta.isEmpty())
        {
            for (std::uint32_t id : wispsToGenerate_(delta, true, after))
            {
                if (prepared.count(id))
                    continue;
                try
                {
                    // A preview must not accept what the full generation at the end of the drag
                    // would refuse.
                    generateInto_(after, id, prepared[id], true);
                }
                catch (const hair::HairError& e)
                {
                    throw hair::InvalidInputException("the strands of wisp " + std::to_string(id) +
                                                      " cannot be generated: " + e.what());
                }
            }
            command = std::make_unique<DocumentEditCommand>(this, name, std::move(delta), -1,
                                                            std::move(prepared));
        }
    }
    catch (const std::bad_alloc&)
    {
        report_(tr("Could not %1: not enough memory.").arg(name.toLower()));
        return false;
    }
    catch (const std::exception& e)
    {
        report_(tr("Could not %1: %2.").arg(name.toLower(), QString::fromStdString(e.what())));
        return false;
    }

    std::optional<MoveKey> openAfter;
    int serialAfter = dragSerial_;
    const int mergeId = move ? moveMergeId_(*move, openAfter, serialAfter) : -1;
    openDrag_ = openAfter;
    dragSerial_ = serialAfter;
    if (!command)
        return true; // the same value again: nothing to undo

    command->setMergeId(mergeId);
    struct Pushing
    {
        bool& flag;
        explicit Pushing(bool& f) : flag(f) { flag = true; }
        ~Pushing() { flag = false; }
    } pushing(pushing_);
    // The command's first redo adopts the strands made above; it cannot fail but in the
    // bookkeeping of a few bytes, which it reports (and then QUndoStack drops the command).
    undo_.push(command.release());
    return true;
}

int StyleSession::moveMergeId_(const MoveKey& move, std::optional<MoveKey>& openAfter,
                               int& serialAfter) const
{
    const bool continues = openDrag_ && openDrag_->wispId == move.wispId &&
                           openDrag_->index == move.index && openDrag_->turn == move.turn;
    if (move.dragging)
    {
        if (!continues)
            ++serialAfter; // a new drag: an id of its own, so it never merges with the last one
        openAfter = move;
        return serialAfter;
    }
    // A plain move: the release of the open drag (merges, then closes it), or a step of its own.
    openAfter.reset();
    return continues ? serialAfter : -1;
}

std::vector<std::uint32_t> StyleSession::wispsToGenerate_(const DocumentDelta& delta, bool forward,
                                                          const hair::StyleDocument& next)
{
    std::vector<std::uint32_t> ids;
    if ((forward ? delta.seedAfter : delta.seedBefore).has_value())
    {
        // The style seed feeds every wisp's streams.
        for (const hair::Wisp& w : next.wisps)
            ids.push_back(w.id);
        return ids;
    }
    for (const DocumentDelta::WispChange& change : delta.wisps)
        if ((forward ? change.after : change.before) && DocumentDelta::changesStrands(change))
            ids.push_back(change.id);
    return ids;
}

bool StyleSession::applyDelta_(const QString& name, const DocumentDelta& delta, bool forward,
                               StrandsById* prepared) noexcept
{
    // While a lost history waits to be cleared, its steps change nothing; a new edit (a first
    // redo, with its strands) applies as usual and stays, as the document.
    if (historyLost_ && !prepared)
        return true;
    struct Busy
    {
        int& count;
        explicit Busy(int& c) : count(c) { ++count; }
        ~Busy() { --count; }
    } busy(busy_);

    // 1. The new document, on a copy: a failure here leaves everything as it was.
    hair::StyleDocument next;
    std::vector<std::uint32_t> regenerate;
    try
    {
        next = doc_;
        delta.applyTo(next, forward);
        regenerate = wispsToGenerate_(delta, forward, next);
    }
    catch (const std::exception& e)
    {
        report_(
            tr("Could not %1 \"%2\": %3")
                .arg(forward ? tr("redo") : tr("undo"), name, QString::fromStdString(e.what())));
        return false;
    }

    // 2. Strands: those prepared by the edit, the others generated now (a seed change all at
    //    once, in parallel, through the runner). A wisp that fails is reported and left empty.
    StrandsById fresh;
    if (prepared)
        fresh.swap(*prepared);
    QStringList failures;
    try
    {
        const bool seedChanged = (forward ? delta.seedAfter : delta.seedBefore).has_value();
        if (seedChanged && fresh.empty() && !regenerate.empty())
            fresh = generateEveryWisp_(next, false);
        for (std::uint32_t id : regenerate)
        {
            if (fresh.count(id))
                continue;
            try
            {
                generateInto_(next, id, fresh[id]);
            }
            catch (const std::exception& e)
            {
                fresh.erase(id);
                failures << tr("The strands of wisp %1 could not be generated: %2")
                                .arg(id)
                                .arg(QString::fromStdString(e.what()));
            }
        }
    }
    catch (const std::exception& e)
    {
        failures << tr("Strands could not be generated: %1").arg(QString::fromStdString(e.what()));
    }

    // 3. Commit: moves and swaps, the document first.
    std::vector<std::uint32_t> removed, added, changed;
    try
    {
        doc_ = std::move(next);
        for (const DocumentDelta::WispChange& change : delta.wisps)
        {
            const std::optional<hair::Wisp>& from = forward ? change.before : change.after;
            const std::optional<hair::Wisp>& to = forward ? change.after : change.before;
            if (!to)
            {
                if (auto it = strands_.find(change.id); it != strands_.end())
                {
                    recycle_(std::move(it->second));
                    strands_.erase(it);
                }
                generations_.erase(change.id);
                previewed_.erase(change.id);
                hidden_.erase(change.id);
                removed.push_back(change.id);
                continue;
            }
            if (std::find(regenerate.begin(), regenerate.end(), change.id) == regenerate.end())
                if (auto it = strands_.find(change.id); it != strands_.end())
                    for (hair::HairStrands::WispRange& range : it->second.wisps)
                        range.colour = to->colour;
            (from ? changed : added).push_back(change.id);
        }
        for (std::uint32_t id : regenerate)
        {
            auto node = fresh.extract(id);
            if (auto it = strands_.find(id); it != strands_.end())
            {
                if (node)
                {
                    std::swap(it->second, node.mapped());
                    recycle_(std::move(node.mapped()));
                }
                else
                    it->second.clear();
            }
            else if (node)
                strands_.insert(std::move(node));
            ++generations_[id];
            if (previewing_)
                previewed_.insert(id);
            else
                previewed_.erase(id);
        }
    }
    catch (const std::exception& e)
    {
        failures << tr("Strands could not be updated: %1").arg(QString::fromStdString(e.what()));
    }
    for (const QString& failure : failures)
        report_(failure);

    // 4. Signals. A view that throws must not take the command with it: the session's state is
    //    complete by now.
    try
    {
        const bool seedChanged = (forward ? delta.seedAfter : delta.seedBefore).has_value();
        for (std::uint32_t id : removed)
            emit wispRemoved(id);
        for (std::uint32_t id : added)
            emit wispAdded(id);
        for (std::uint32_t id : changed)
            emit wispChanged(id);
        if (seedChanged)
            for (const hair::Wisp& w : doc_.wisps)
                if (std::find(changed.begin(), changed.end(), w.id) == changed.end() &&
                    std::find(added.begin(), added.end(), w.id) == added.end())
                    emit strandsChanged(w.id);
        if (seedChanged || (forward ? delta.defaultsAfter : delta.defaultsBefore))
            emit defaultsChanged();
    }
    catch (const std::exception& e)
    {
        report_(tr("A view could not follow the change: %1").arg(QString::fromStdString(e.what())));
    }
    catch (...)
    {
        report_(tr("A view could not follow the change."));
    }
    return true;
}

std::optional<std::uint32_t> StyleSession::createWisp(std::vector<std::uint32_t> triangles)
{
    std::uint32_t id = 0;
    const bool ok = apply_(tr("Create Wisp"), [&](hair::StyleDocument& doc) {
        id = hair::edit::create_wisp(doc, *head_, std::move(triangles));
    });
    return ok ? std::optional<std::uint32_t>(id) : std::nullopt;
}

bool StyleSession::setWispTriangles(std::uint32_t id, std::vector<std::uint32_t> triangles)
{
    return apply_(tr("Change Wisp Triangles"), [&](hair::StyleDocument& doc) {
        hair::edit::set_wisp_triangles(doc, *head_, id, std::move(triangles));
    });
}

bool StyleSession::deleteWisp(std::uint32_t id)
{
    return apply_(tr("Delete Wisp"),
                  [&](hair::StyleDocument& doc) { hair::edit::delete_wisp(doc, id); });
}

bool StyleSession::renameWisp(std::uint32_t id, const QString& name)
{
    const QString trimmed = name.trimmed();
    return apply_(tr("Rename Wisp"), [&](hair::StyleDocument& doc) {
        hair::Wisp& w = wispOrThrow(doc, id);
        if (trimmed.isEmpty())
            throw hair::InvalidInputException("a wisp needs a name");
        w.name = toStd(trimmed);
    });
}

bool StyleSession::setWispColour(std::uint32_t id, const std::array<float, 3>& colour)
{
    return apply_(tr("Change Wisp Colour"), [&](hair::StyleDocument& doc) {
        hair::Wisp& w = wispOrThrow(doc, id);
        for (float c : colour)
            if (!(c >= 0.0f && c <= 1.0f))
                throw hair::InvalidInputException("colour components must be between 0 and 1");
        w.colour = colour;
    });
}

bool StyleSession::setWispSeed(std::uint32_t id, std::uint64_t seed)
{
    return apply_(tr("Change Wisp Seed"),
                  [&](hair::StyleDocument& doc) { wispOrThrow(doc, id).seed = seed; });
}

bool StyleSession::setParams(std::uint32_t id, const hair::DistributionParams& params)
{
    const hair::Wisp* w = doc_.find_wisp(id);
    const QString name = w ? paramsEditName(w->params, params) : tr("Change Wisp Parameters");
    return apply_(name, [&](hair::StyleDocument& doc) { hair::edit::set_params(doc, id, params); });
}

bool StyleSession::addControlPoint(std::uint32_t id, const glm::dvec3& position)
{
    return apply_(tr("Add Control Point"), [&](hair::StyleDocument& doc) {
        hair::edit::add_control_point(doc, id, position);
    });
}

bool StyleSession::insertControlPoint(std::uint32_t id, std::size_t index,
                                      const glm::dvec3& position)
{
    return apply_(tr("Insert Control Point"), [&](hair::StyleDocument& doc) {
        hair::edit::insert_control_point(doc, id, index, position);
    });
}

bool StyleSession::moveControlPoint(std::uint32_t id, std::size_t index, const glm::dvec3& position,
                                    bool dragging)
{
    return apply_(
        tr("Move Control Point"),
        [&](hair::StyleDocument& doc) { hair::edit::move_control_point(doc, id, index, position); },
        MoveKey{id, index, dragging});
}

void StyleSession::finishDrag()
{
    openDrag_.reset();
}

bool StyleSession::deleteControlPoint(std::uint32_t id, std::size_t index)
{
    return apply_(tr("Delete Control Point"), [&](hair::StyleDocument& doc) {
        hair::edit::delete_control_point(doc, id, index);
    });
}

bool StyleSession::rotateStylingFrame(std::uint32_t id, std::size_t index, hair::StylingAxis about,
                                      double angle, bool dragging)
{
    return apply_(
        tr("Rotate Styling Axes"),
        [&](hair::StyleDocument& doc) {
            hair::edit::rotate_styling_frame(doc, id, index, about, angle);
        },
        MoveKey{id, index, dragging, true});
}

bool StyleSession::pasteKeyStrand(std::uint32_t sourceId, std::uint32_t targetId)
{
    return apply_(tr("Paste Key Strand"), [&](hair::StyleDocument& doc) {
        hair::edit::paste_key_strand(doc, sourceId, targetId);
    });
}

bool StyleSession::mirrorKeyStrand(std::uint32_t sourceId, std::uint32_t targetId)
{
    return apply_(tr("Mirror Key Strand"), [&](hair::StyleDocument& doc) {
        hair::edit::mirror_key_strand(doc, sourceId, targetId);
    });
}

std::optional<std::uint32_t> StyleSession::mirrorWisp(std::uint32_t sourceId)
{
    std::uint32_t id = 0;
    const bool ok = apply_(tr("Mirror Wisp"), [&](hair::StyleDocument& doc) {
        id = hair::edit::mirror_wisp(doc, *head_, sourceId);
    });
    return ok ? std::optional<std::uint32_t>(id) : std::nullopt;
}

bool StyleSession::setDefaults(const hair::StyleDefaults& defaults)
{
    return apply_(tr("Change Style Defaults"), [&](hair::StyleDocument& doc) {
        checkDefaults(defaults);
        doc.defaults = defaults;
    });
}

bool StyleSession::setStyleSeed(std::uint64_t seed)
{
    if (!head_ || seed == doc_.seed)
        return apply_(tr("Change Style Seed"), [&](hair::StyleDocument& doc) { doc.seed = seed; });
    // Generate the new strands first, where the user can cancel; the push then takes them (a
    // wisp missing there, after a failure, is generated by apply_, which refuses what fails).
    StrandsById strands;
    try
    {
        hair::StyleDocument after = doc_;
        after.seed = seed;
        strands = generateEveryWisp_(after, true);
    }
    catch (const hair::GenerationCancelled&)
    {
        return false;
    }
    catch (const std::exception& e)
    {
        report_(tr("Could not change style seed: %1.").arg(QString::fromStdString(e.what())));
        return false;
    }
    return apply_(
        tr("Change Style Seed"), [&](hair::StyleDocument& doc) { doc.seed = seed; }, {},
        std::move(strands));
}

// --- view state ---

void StyleSession::setWispVisible(std::uint32_t id, bool visible)
{
    if (!doc_.find_wisp(id) || isWispVisible(id) == visible)
        return;
    if (visible)
        hidden_.erase(id);
    else
        hidden_.insert(id);
    emit wispVisibilityChanged(id, visible);
}

bool StyleSession::isWispVisible(std::uint32_t id) const
{
    return hidden_.count(id) == 0;
}
