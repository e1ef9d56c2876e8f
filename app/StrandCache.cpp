#include "StrandCache.h"

#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>

#include "hair/base/errors.h"

namespace {

const hair::HairStrands& emptyStrands()
{
    static const hair::HairStrands empty;
    return empty;
}

} // namespace

const hair::HairStrands& StrandCache::strands(std::uint32_t wispId) const
{
    const auto it = strands_.find(wispId);
    return it == strands_.end() ? emptyStrands() : it->second;
}

std::size_t StrandCache::totalStrandCount() const
{
    std::size_t total = 0;
    for (const auto& [id, s] : strands_)
        total += s.strand_count();
    return total;
}

void StrandCache::styleStrands(const hair::StyleDocument& doc, hair::HairStrands& all) const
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
    for (const hair::Wisp& w : doc.wisps)
        if (const auto it = strands_.find(w.id); it != strands_.end())
            hair::append_strands(all, it->second);
}

double StrandCache::achievedDensity(std::uint32_t wispId) const
{
    const hair::HairStrands& s = strands(wispId);
    if (s.wisps.empty() || !(s.wisps.front().area_cm2 > 0.0))
        return 0.0;
    return s.wisps.front().strand_count / s.wisps.front().area_cm2;
}

std::uint64_t StrandCache::generationCount(std::uint32_t wispId) const
{
    const auto it = generations_.find(wispId);
    return it == generations_.end() ? 0 : it->second;
}

std::uint64_t StrandCache::strandsStamp(std::uint32_t wispId) const
{
    const auto it = stamps_.find(wispId);
    return it == stamps_.end() ? 0 : it->second;
}

void StrandCache::setPreviewFraction(double fraction)
{
    if (!(fraction > 0.0))
        fraction = 1e-3;
    previewFraction_ = std::min(fraction, 1.0);
}

std::set<std::uint32_t> StrandCache::setPreviewing(bool on)
{
    if (previewing_ == on)
        return {};
    previewing_ = on;
    if (on)
        return {}; // wisps switch to the preview fraction as edits touch them
    std::set<std::uint32_t> touched = std::move(previewed_);
    previewed_.clear();
    return touched;
}

void StrandCache::reset(StrandsById strands, const hair::StyleDocument& doc)
{
    strands_ = std::move(strands);
    generations_.clear();
    stamps_.clear();
    previewed_.clear();
    for (const hair::Wisp& w : doc.wisps)
    {
        generations_[w.id] = 1;
        stamps_[w.id] = ++lastStamp_;
        if (previewing_)
            previewed_.insert(w.id);
    }
}

void StrandCache::generateInto(const hair::Head& head, const hair::StyleDocument& doc,
                               std::uint32_t id, hair::HairStrands& out, bool budgetInFull)
{
    if (!spare_.empty())
    {
        out = std::move(spare_.back());
        spare_.pop_back();
    }
    hair::GenerationOptions options;
    options.strand_fraction = fraction();
    options.memory_budget_bytes = memoryBudget_;
    options.budget_in_full = budgetInFull;
    hair::generate_wisp(doc, id, head, out, options);
}

void StrandCache::recycle_(hair::HairStrands&& strands) noexcept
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

void StrandCache::counted_(std::uint32_t id)
{
    ++generations_[id];
    stamps_[id] = ++lastStamp_;
    if (previewing_)
        previewed_.insert(id);
    else
        previewed_.erase(id);
}

void StrandCache::regenerate(const hair::Head& head, const hair::StyleDocument& doc,
                             std::uint32_t id)
{
    hair::HairStrands fresh;
    try
    {
        generateInto(head, doc, id, fresh);
        std::swap(strands_[id], fresh);
        recycle_(std::move(fresh));
    }
    catch (...)
    {
        // The wisp stays in the document, without strands.
        if (auto it = strands_.find(id); it != strands_.end())
            it->second.clear();
        counted_(id);
        throw;
    }
    counted_(id);
}

StrandCache::StrandsById StrandCache::generateEveryWisp(const hair::Head& head,
                                                        const hair::StyleDocument& doc,
                                                        bool cancellable,
                                                        const LongWorkRunner& runner,
                                                        const QString& label) const
{
    StrandsById strands;
    bool failed = false;
    const double at = fraction();
    const std::uint64_t budget = memoryBudget_;
    const auto work = [&](const Progress& progress) {
        try
        {
            strands = generateAll(doc, head, at, progress, budget);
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
    if (runner)
    {
        // A runner that gives up although no cancel was offered (its dialog closed) is a failure
        // like any other: the caller generates in place.
        if (!runner(label, cancellable, work))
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

void StrandCache::erase(std::uint32_t id)
{
    if (auto it = strands_.find(id); it != strands_.end())
    {
        recycle_(std::move(it->second));
        strands_.erase(it);
    }
    generations_.erase(id);
    stamps_.erase(id);
    previewed_.erase(id);
}

void StrandCache::setColour(std::uint32_t id, const std::array<float, 3>& colour)
{
    if (auto it = strands_.find(id); it != strands_.end())
        for (hair::HairStrands::WispRange& range : it->second.wisps)
            range.colour = colour;
}

void StrandCache::adopt(std::uint32_t id, StrandsById& fresh)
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
    counted_(id);
}

StrandCache::StrandsById StrandCache::generateAll(const hair::StyleDocument& doc,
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
