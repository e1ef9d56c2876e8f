#pragma once

#include <tbb/task_arena.h>

namespace hair {

//! Runs `f` on at most `threads` threads (0 = all of the default arena). An arena of its own is
//! made only to use fewer threads than the default one has: making one costs.
template <class F>
void run_in_arena(int threads, F&& f)
{
    if (threads > 0 && threads < tbb::this_task_arena::max_concurrency())
    {
        tbb::task_arena arena(threads);
        arena.execute(f);
    }
    else
        f();
}

} // namespace hair
