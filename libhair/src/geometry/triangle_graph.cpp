#include "geometry/triangle_graph.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <glm/geometric.hpp>

namespace hair::detail {

TriangleGraph build_triangle_graph(const Head& head, const std::vector<std::uint32_t>& triangles)
{
    const TriangleMesh& mesh = head.mesh();
    TriangleGraph g;
    g.triangle = triangles;
    const std::size_t n = triangles.size();
    g.area.resize(n);
    g.centroid.resize(n);
    struct EdgeEntry
    {
        std::uint64_t key;
        std::uint32_t local;
    };
    std::vector<EdgeEntry> edges;
    edges.reserve(3 * n);
    for (std::size_t i = 0; i < n; ++i)
    {
        const std::uint32_t t = triangles[i];
        g.area[i] = head.triangle_areas()[t];
        g.centroid[i] = triangle_centroid(mesh, t);
        const Triangle& tri = mesh.triangles[t];
        for (int k = 0; k < 3; ++k)
        {
            std::uint64_t a = tri[static_cast<std::size_t>(k)];
            std::uint64_t b = tri[static_cast<std::size_t>((k + 1) % 3)];
            if (a == b)
                continue;
            if (a > b)
                std::swap(a, b);
            edges.push_back({(a << 32) | b, static_cast<std::uint32_t>(i)});
        }
    }
    std::sort(edges.begin(), edges.end(), [](const EdgeEntry& x, const EdgeEntry& y) {
        return x.key != y.key ? x.key < y.key : x.local < y.local;
    });
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    for (std::size_t i = 0; i < edges.size();)
    {
        std::size_t j = i;
        while (j < edges.size() && edges[j].key == edges[i].key)
            ++j;
        for (std::size_t a = i; a < j; ++a)
            for (std::size_t b = a + 1; b < j; ++b)
                if (edges[a].local != edges[b].local)
                {
                    pairs.emplace_back(edges[a].local, edges[b].local);
                    pairs.emplace_back(edges[b].local, edges[a].local);
                }
        i = j;
    }
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    g.offset.assign(n + 1, 0);
    for (const auto& p : pairs)
        ++g.offset[p.first + 1];
    for (std::size_t i = 0; i < n; ++i)
        g.offset[i + 1] += g.offset[i];
    g.neighbour.resize(pairs.size());
    g.weight.resize(pairs.size());
    for (std::size_t e = 0; e < pairs.size(); ++e)
    {
        g.neighbour[e] = pairs[e].second;
        // Never zero, so that Dijkstra's trees are proper even for coincident centroids.
        g.weight[e] = glm::length(g.centroid[pairs[e].first] - g.centroid[pairs[e].second]) + 1e-12;
    }
    return g;
}

bool RegionCut::stays_connected_without(const TriangleGraph& g, const std::vector<int>& owner,
                                        int s, std::uint32_t t, std::size_t region_size)
{
    if (region_size <= 1)
        return false;
    std::uint32_t start = t;
    for (std::uint32_t e = g.offset[t]; e < g.offset[t + 1]; ++e)
        if (owner[g.neighbour[e]] == s)
        {
            start = g.neighbour[e];
            break;
        }
    if (start == t)
        return false;
    if (mark_.size() != g.size())
    {
        mark_.assign(g.size(), 0);
        stamp_ = 0;
    }
    ++stamp_;
    mark_[t] = stamp_;
    mark_[start] = stamp_;
    stack_.assign(1, start);
    std::size_t reached = 1;
    while (!stack_.empty())
    {
        const std::uint32_t v = stack_.back();
        stack_.pop_back();
        for (std::uint32_t e = g.offset[v]; e < g.offset[v + 1]; ++e)
        {
            const std::uint32_t u = g.neighbour[e];
            if (owner[u] == s && mark_[u] != stamp_)
            {
                mark_[u] = stamp_;
                ++reached;
                stack_.push_back(u);
            }
        }
    }
    return reached == region_size - 1;
}

std::vector<int> graph_components(const TriangleGraph& g, int& count)
{
    std::vector<int> comp(g.size(), -1);
    count = 0;
    std::vector<std::uint32_t> stack;
    for (std::size_t s = 0; s < g.size(); ++s)
    {
        if (comp[s] >= 0)
            continue;
        comp[s] = count;
        stack.assign(1, static_cast<std::uint32_t>(s));
        while (!stack.empty())
        {
            const std::uint32_t v = stack.back();
            stack.pop_back();
            for (std::uint32_t e = g.offset[v]; e < g.offset[v + 1]; ++e)
                if (comp[g.neighbour[e]] < 0)
                {
                    comp[g.neighbour[e]] = count;
                    stack.push_back(g.neighbour[e]);
                }
        }
        ++count;
    }
    return comp;
}

std::vector<int> allocate_wisps(const std::vector<double>& weight,
                                const std::vector<std::size_t>& size, int count)
{
    const std::size_t m = weight.size();
    std::vector<int> k(m, 0);
    std::vector<std::size_t> order(m);
    for (std::size_t i = 0; i < m; ++i)
        order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return weight[a] > weight[b]; });
    int left = count;
    for (std::size_t i : order)
        if (left > 0)
        {
            k[i] = 1;
            --left;
        }
    // The rest one at a time to the piece whose weight per wisp is largest.
    while (left > 0)
    {
        std::size_t best = m;
        double best_ratio = -1.0;
        for (std::size_t i : order)
        {
            if (k[i] == 0 || static_cast<std::size_t>(k[i]) >= size[i])
                continue;
            const double ratio = weight[i] / k[i];
            if (ratio > best_ratio)
            {
                best_ratio = ratio;
                best = i;
            }
        }
        if (best == m)
            break;
        ++k[best];
        --left;
    }
    return k;
}

void NodeHeap::push(double dist, std::uint32_t node)
{
    std::size_t i = items_.size();
    items_.push_back({dist, node});
    Item* h = items_.data();
    const Item item = h[i];
    while (i > 0)
    {
        const std::size_t parent = (i - 1) / 2;
        if (!before(item, h[parent]))
            break;
        h[i] = h[parent];
        i = parent;
    }
    h[i] = item;
}

NodeHeap::Item NodeHeap::pop()
{
    Item* h = items_.data();
    const Item top = h[0];
    const Item last = h[items_.size() - 1];
    items_.pop_back();
    const std::size_t n = items_.size();
    if (n == 0)
        return top;
    std::size_t i = 0;
    for (;;)
    {
        std::size_t child = 2 * i + 1;
        if (child >= n)
            break;
        if (child + 1 < n && before(h[child + 1], h[child]))
            ++child;
        if (!before(h[child], last))
            break;
        h[i] = h[child];
        i = child;
    }
    h[i] = last;
    return top;
}

std::array<float, 3> numbered_wisp_colour(std::size_t i)
{
    const double h = std::fmod(0.08 + 0.61803398874989485 * static_cast<double>(i), 1.0);
    const double s = 0.45, v = 0.75;
    const double hh = h * 6.0;
    const int sector = static_cast<int>(hh) % 6;
    const double f = hh - std::floor(hh);
    const double pp = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
    const double rgb[6][3] = {{v, t, pp}, {q, v, pp}, {pp, v, t},
                              {pp, q, v}, {t, pp, v}, {v, pp, q}};
    return {static_cast<float>(rgb[sector][0]), static_cast<float>(rgb[sector][1]),
            static_cast<float>(rgb[sector][2])};
}

} // namespace hair::detail
