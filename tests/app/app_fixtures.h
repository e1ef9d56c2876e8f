#pragma once
// Fixtures shared by the app/ test suites: the default head, loaded once per process.

#include <cstdint>
#include <memory>
#include <vector>

#include "StyleSession.h"

namespace apptest {

inline std::shared_ptr<hair::Head> sharedDefaultHead()
{
    static const std::shared_ptr<hair::Head> head = StyleSession::loadDefaultHead();
    return head;
}

//! `count` scalp triangles of the default head starting at scalp index `first`.
inline std::vector<std::uint32_t> scalpTriangles(std::size_t first, std::size_t count)
{
    const auto& scalp = sharedDefaultHead()->scalp_triangles();
    return {scalp.begin() + static_cast<std::ptrdiff_t>(first),
            scalp.begin() + static_cast<std::ptrdiff_t>(first + count)};
}

} // namespace apptest
