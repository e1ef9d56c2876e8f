#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <vector>

#include <QString>

#include "hair/generation/hair_strands.h"
#include "hair/generation/wisp_generator.h"
#include "hair/head/head.h"
#include "hair/style/style_document.h"

//! The generated strands of every wisp of the open style (StyleSession's), and how they are
//! (re)generated: at the preview fraction while previewing, within the memory budget, with the
//! buffers of replaced strands reused. It knows neither the undo history nor the signals: the
//! session decides which wisps to regenerate and announces them.
class StrandCache
{
public:
    using StrandsById = std::map<std::uint32_t, hair::HairStrands>;
    //! Reports the fraction done in [0, 1]; returning false cancels. As hair::GenerationOptions::
    //! progress, but it may be called from any of the generating threads (one call at a time).
    using Progress = std::function<bool(double)>;
    //! StyleSession::LongWorkRunner: runs `work` (e.g. on a worker thread under a progress
    //! dialog); false when the user cancelled it.
    using LongWorkRunner = std::function<bool(const QString& label, bool cancellable,
                                              const std::function<void(const Progress&)>& work)>;

    //! The strands of one wisp (empty for an unknown wisp or one whose generation failed).
    const hair::HairStrands& strands(std::uint32_t wispId) const;
    std::size_t totalStrandCount() const;
    //! Every wisp's strands in `doc`'s order in `out` (cleared first, its capacity kept).
    //! \throw hair::InvalidInputException as hair::append_strands.
    void styleStrands(const hair::StyleDocument& doc, hair::HairStrands& out) const;
    //! Strands per cm^2 generated for a wisp (0 for an unknown or zero-area wisp).
    double achievedDensity(std::uint32_t wispId) const;
    //! Generations of a wisp since the last reset (the reset's own counts as one).
    std::uint64_t generationCount(std::uint32_t wispId) const;
    //! A stamp of the wisp's current strands, never given to other strands in this cache's life
    //! (a reset or a regeneration gives a new one; a colour change does not): equal stamps mean
    //! the same points. 0 for a wisp without strands here.
    std::uint64_t strandsStamp(std::uint32_t wispId) const;

    //! (0, 1]; values <= 0 are taken as 1e-3.
    void setPreviewFraction(double fraction);
    double previewFraction() const { return previewFraction_; }
    //! Turns previewing on or off; turning it off returns the wisps generated at the preview
    //! fraction (to be regenerated in full by the caller), and forgets them.
    std::set<std::uint32_t> setPreviewing(bool on);
    bool isPreviewing() const { return previewing_; }
    //! The fraction wisps are generated at now.
    double fraction() const { return previewing_ ? previewFraction_ : 1.0; }
    //! Bytes one generation may take (0 is taken as 1).
    void setMemoryBudget(std::uint64_t bytes) { memoryBudget_ = std::max<std::uint64_t>(bytes, 1); }
    std::uint64_t memoryBudget() const { return memoryBudget_; }

    //! Takes `strands` as every wisp's of `doc` (a new, opened or imported style): one generation
    //! each, at the preview fraction while previewing.
    void reset(StrandsById strands, const hair::StyleDocument& doc);

    //! Generates wisp `id` of `doc` on `head` into `out` at the current fraction within the
    //! memory budget (checked as for the full generation when `budgetInFull`), reusing a spare
    //! buffer. \throw as hair::generate_wisp.
    void generateInto(const hair::Head& head, const hair::StyleDocument& doc, std::uint32_t id,
                      hair::HairStrands& out, bool budgetInFull = false);
    //! Regenerates wisp `id` of `doc` in place and counts it. On failure the wisp is left without
    //! strands (still counted) and the error is rethrown.
    void regenerate(const hair::Head& head, const hair::StyleDocument& doc, std::uint32_t id);
    //! Every wisp of `doc` on `head` at the current fraction, in parallel, through `runner`
    //! (in place without one) under `label`. Empty when it fails or the runner gives up without a
    //! cancel being offered (the caller then generates wisp by wisp, reporting each failure).
    //! \throw hair::GenerationCancelled only when `cancellable` and the user cancelled.
    StrandsById generateEveryWisp(const hair::Head& head, const hair::StyleDocument& doc,
                                  bool cancellable, const LongWorkRunner& runner,
                                  const QString& label) const;
    //! Every wisp's strands of `doc` on `head`, the wisps generated in parallel (one
    //! single-threaded hair::generate_wisp per wisp), reporting to `progress`.
    //! \throw hair::HairError as hair::generate_wisp; hair::GenerationCancelled when `progress`
    //! returns false.
    static StrandsById generateAll(const hair::StyleDocument& doc, const hair::Head& head,
                                   double fraction, const Progress& progress = {},
                                   std::uint64_t memoryBudget = hair::default_memory_budget_bytes);

    // --- an undo step's commit (StyleSession::applyDelta_): moves and swaps only ---
    //! A removed wisp: its strands go (their buffer kept as a spare), its counts too.
    void erase(std::uint32_t id);
    //! A colour change regenerates nothing: the wisp's strand ranges take the colour.
    void setColour(std::uint32_t id, const std::array<float, 3>& colour);
    //! Makes `fresh[id]` the wisp's strands (taken out of `fresh`; none there: the wisp is left
    //! without strands, its generation failed) and counts a generation at the current fraction.
    void adopt(std::uint32_t id, StrandsById& fresh);

private:
    //! A buffer no longer needed, kept for the next generation (its capacity is reused).
    void recycle_(hair::HairStrands&& strands) noexcept;
    void counted_(std::uint32_t id);

    StrandsById strands_;
    std::map<std::uint32_t, std::uint64_t> generations_;
    std::map<std::uint32_t, std::uint64_t> stamps_;
    std::uint64_t lastStamp_{0};
    std::set<std::uint32_t> previewed_; //!< wisps whose strands are at the preview fraction
    double previewFraction_{0.1};
    bool previewing_{false};
    std::uint64_t memoryBudget_{hair::default_memory_budget_bytes};
    std::vector<hair::HairStrands> spare_; //!< buffers of replaced strands, for reuse
};
