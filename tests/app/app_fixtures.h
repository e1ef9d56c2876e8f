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

//! The demo style (StyleSession::defaultStylePath()) as StyleSession::openStyle loads it, read
//! and generated once per process: a test that needs a session on it for each of its functions
//! adopts a copy (openDemoStyle) instead of generating its 94,446 strands again (seconds in Debug,
//! tens of seconds under the sanitizers). Tests of opening itself still call openStyle.
inline const StyleSession::LoadedStyle& demoStyle()
{
    static const StyleSession::LoadedStyle loaded =
        StyleSession::loadStyle(StyleSession::defaultStylePath(), {}, 1.0);
    return loaded;
}

//! Makes `session`'s document the demo style, as openStyle(defaultStylePath()) would (a copy of
//! demoStyle(): the same document, strands, path and head).
inline void openDemoStyle(StyleSession& session)
{
    session.adoptStyle(demoStyle());
}

//! `count` scalp triangles of the default head starting at scalp index `first`.
inline std::vector<std::uint32_t> scalpTriangles(std::size_t first, std::size_t count)
{
    const auto& scalp = sharedDefaultHead()->scalp_triangles();
    return {scalp.begin() + static_cast<std::ptrdiff_t>(first),
            scalp.begin() + static_cast<std::ptrdiff_t>(first + count)};
}

} // namespace apptest
