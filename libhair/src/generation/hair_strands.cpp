#include "hair/generation/hair_strands.h"

#include <cstdint>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "hair/base/errors.h"

namespace hair {

namespace {

constexpr std::size_t huge_page_bytes = std::size_t{2} << 20;

// Freed blocks of 2 MiB or more kept for the next buffer: a new HairStrands then reuses memory
// whose pages are already there instead of taking page faults (the kernel zeroes every new page;
// on these machines first touching 38 MB costs 17 ms in 4 KiB pages and 5 ms in huge pages, as
// much as a third of a generation). At most two blocks and 1 GiB are kept.
class BlockCache
{
public:
    void* take(std::size_t bytes)
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        // The smallest block that fits and wastes at most half of itself.
        std::size_t best = blocks_.size();
        for (std::size_t i = 0; i < blocks_.size(); ++i)
            if (blocks_[i].bytes >= bytes && blocks_[i].bytes / 2 <= bytes &&
                (best == blocks_.size() || blocks_[i].bytes < blocks_[best].bytes))
                best = i;
        if (best == blocks_.size())
            return nullptr;
        void* p = blocks_[best].p;
        total_ -= blocks_[best].bytes;
        blocks_.erase(blocks_.begin() + static_cast<std::ptrdiff_t>(best));
        return p;
    }

    void give(void* p, std::size_t bytes)
    {
        std::vector<void*> evicted;
        {
            const std::lock_guard<std::mutex> lock(mutex_);
            blocks_.push_back({p, bytes});
            total_ += bytes;
            while (blocks_.size() > max_blocks || total_ > max_bytes)
            {
                evicted.push_back(blocks_.front().p);
                total_ -= blocks_.front().bytes;
                blocks_.erase(blocks_.begin());
            }
        }
        for (void* e : evicted)
            std::free(e);
    }

    void clear()
    {
        std::vector<Block> blocks;
        {
            const std::lock_guard<std::mutex> lock(mutex_);
            blocks.swap(blocks_);
            total_ = 0;
        }
        for (const Block& b : blocks)
            std::free(b.p);
    }

private:
    struct Block
    {
        void* p;
        std::size_t bytes;
    };
    static constexpr std::size_t max_blocks = 2;
    static constexpr std::size_t max_bytes = std::size_t{1} << 30;
    std::mutex mutex_;
    std::vector<Block> blocks_;
    std::size_t total_{0};
};

// Never destroyed: a HairStrands of static storage may free its buffer after any destructor of
// this file's statics has run.
BlockCache& block_cache()
{
    static BlockCache* cache = new BlockCache;
    return *cache;
}

std::size_t whole_huge_pages(std::size_t bytes)
{
    return (bytes + huge_page_bytes - 1) / huge_page_bytes * huge_page_bytes;
}

} // namespace

void* allocate_point_block(std::size_t bytes)
{
    if (bytes < huge_page_bytes)
    {
        if (void* p = std::malloc(bytes == 0 ? 1 : bytes))
            return p;
        throw std::bad_alloc();
    }
    // Whole huge pages, aligned, so that the kernel can back every one of them with one page.
    if (bytes > std::size_t(-1) - huge_page_bytes)
        throw std::bad_alloc();
    const std::size_t rounded = whole_huge_pages(bytes);
    if (void* p = block_cache().take(rounded))
        return p;
    void* p = std::aligned_alloc(huge_page_bytes, rounded);
    if (!p)
        throw std::bad_alloc();
#if defined(MADV_HUGEPAGE)
    // Advice only: without transparent huge pages the block is ordinary memory.
    madvise(p, rounded, MADV_HUGEPAGE);
#endif
    return p;
}

void free_point_block(void* block, std::size_t bytes) noexcept
{
    if (!block)
        return;
    if (bytes < huge_page_bytes)
    {
        std::free(block);
        return;
    }
    try
    {
        block_cache().give(block, whole_huge_pages(bytes));
    }
    catch (...) // no memory for the cache's list: the block goes back to the system
    {
        std::free(block);
    }
}

void release_point_blocks() noexcept
{
    block_cache().clear();
}

std::string wisp_label(const HairStrands& strands, std::size_t w)
{
    return "wisps[" + std::to_string(w) + "] (id " + std::to_string(strands.wisps[w].wisp_id) + ")";
}

void check_strand_offsets(const HairStrands& strands)
{
    if (strands.points.size() % 3 != 0)
        throw InvalidInputException("hair strands: points holds " +
                                    std::to_string(strands.points.size()) +
                                    " floats, not a multiple of 3");
    const std::size_t strand_count = strands.strand_count();
    if (strands.strand_offsets.empty())
    {
        if (!strands.points.empty())
            throw InvalidInputException("hair strands: points without strand_offsets");
    }
    else
    {
        if (strands.strand_offsets.front() != 0)
            throw InvalidInputException("hair strands: strand_offsets[0] is " +
                                        std::to_string(strands.strand_offsets.front()) +
                                        ", expected 0");
        for (std::size_t s = 0; s < strand_count; ++s)
            if (strands.strand_offsets[s + 1] < strands.strand_offsets[s])
                throw InvalidInputException("hair strands: strand_offsets[" +
                                            std::to_string(s + 1) + "] is smaller than entry " +
                                            std::to_string(s));
        if (strands.strand_offsets.back() != strands.point_count())
            throw InvalidInputException("hair strands: strand_offsets ends at " +
                                        std::to_string(strands.strand_offsets.back()) +
                                        " but there are " + std::to_string(strands.point_count()) +
                                        " points");
    }
}

void check_strand_layout(const HairStrands& strands)
{
    check_strand_offsets(strands);
    const std::size_t strand_count = strands.strand_count();
    std::size_t next = 0;
    for (std::size_t w = 0; w < strands.wisps.size(); ++w)
    {
        const HairStrands::WispRange& range = strands.wisps[w];
        if (range.first_strand != next)
            throw InvalidInputException("hair strands: " + wisp_label(strands, w) +
                                        " starts at strand " + std::to_string(range.first_strand) +
                                        ", expected " + std::to_string(next) +
                                        " (wisps must cover strands in order)");
        next += range.strand_count;
        if (next > strand_count)
            throw InvalidInputException("hair strands: " + wisp_label(strands, w) +
                                        " ends at strand " + std::to_string(next) +
                                        " past the strand count " + std::to_string(strand_count));
    }
    if (next != strand_count)
        throw InvalidInputException("hair strands: wisps cover " + std::to_string(next) +
                                    " strands of " + std::to_string(strand_count));
}

void append_strands(HairStrands& out, const HairStrands& more)
{
    const auto lengths = [](const HairStrands& s, const char* which) {
        if (s.lengths.size() != s.strand_count())
            throw InvalidInputException(std::string("append strands: ") + which + " has " +
                                        std::to_string(s.lengths.size()) + " lengths for " +
                                        std::to_string(s.strand_count()) + " strands");
    };
    // `more` in full; `out` only at its ends, so that appending many wisps one by one stays
    // linear (what earlier appends made is consistent by construction).
    try
    {
        check_strand_layout(more);
    }
    catch (const InvalidInputException& e)
    {
        throw InvalidInputException(std::string("append strands: the strands appended: ") +
                                    e.what());
    }
    lengths(more, "the strands appended");
    lengths(out, "the target");
    if (out.points.size() % 3 != 0 || (out.strand_offsets.empty() && !out.points.empty()) ||
        (!out.strand_offsets.empty() &&
         (out.strand_offsets.front() != 0 || out.strand_offsets.back() != out.point_count())))
        throw InvalidInputException("append strands: the target's strand_offsets do not start at 0 "
                                    "and end at its point count " +
                                    std::to_string(out.point_count()));
    const std::size_t covered = out.wisps.empty() ? 0
                                                  : std::size_t{out.wisps.back().first_strand} +
                                                        out.wisps.back().strand_count;
    if (covered != out.strand_count())
        throw InvalidInputException("append strands: the target's wisps cover " +
                                    std::to_string(covered) + " strands of " +
                                    std::to_string(out.strand_count()));
    constexpr std::size_t limit = std::numeric_limits<std::uint32_t>::max();
    const std::size_t points = out.point_count(), strands = out.strand_count();
    if (points + more.point_count() > limit || strands + more.strand_count() > limit)
        throw InvalidInputException("append strands: the result would have " +
                                    std::to_string(points + more.point_count()) + " points and " +
                                    std::to_string(strands + more.strand_count()) +
                                    " strands (at most " + std::to_string(limit) + " each)");
    const auto point_shift = static_cast<std::uint32_t>(points);
    const auto strand_shift = static_cast<std::uint32_t>(strands);
    if (!more.strand_offsets.empty())
    {
        out.points.insert(out.points.end(), more.points.begin(), more.points.end());
        if (out.strand_offsets.empty())
            out.strand_offsets.push_back(0);
        out.strand_offsets.reserve(out.strand_offsets.size() + more.strand_count());
        for (std::size_t s = 1; s < more.strand_offsets.size(); ++s)
            out.strand_offsets.push_back(more.strand_offsets[s] + point_shift);
        out.lengths.insert(out.lengths.end(), more.lengths.begin(), more.lengths.end());
    }
    for (HairStrands::WispRange range : more.wisps)
    {
        range.first_strand += strand_shift;
        out.wisps.push_back(range);
    }
}

} // namespace hair
