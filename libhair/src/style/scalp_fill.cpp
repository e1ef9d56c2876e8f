#include "hair/style/scalp_fill.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <set>
#include <sstream>
#include <string>
#include <utility>

#include <Eigen/Eigenvalues>
#include <glm/geometric.hpp>
#include <tbb/parallel_for.h>

#include "hair/base/errors.h"
#include "hair/base/random.h"
#include "hair/base/text.h"
#include "hair/geometry/catmull_rom.h"
#include "hair/head/head_volume.h"
#include "geometry/triangle_graph.h"

namespace hair {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using detail::TriangleGraph;

// ---------------------------------------------------------------------------------------------
// Partition of one connected piece (nodes: local indices of the graph).

class PiecePartition
{
public:
    PiecePartition(const TriangleGraph& g, std::vector<std::uint32_t> nodes, int k,
                   std::uint64_t seed)
        : g_(g), nodes_(std::move(nodes)), k_(k), seed_(seed)
    {
        for (std::uint32_t v : nodes_)
            total_ += g_.area[v];
        mean_ = total_ / k_;
        // A wisp's radius, the scale of the balancing weights.
        spacing_ = std::sqrt(mean_);
        owner_.assign(g_.size(), -1);
        dist_.assign(g_.size(), kInf);
        weights_.assign(static_cast<std::size_t>(k_), 0.0);
    }

    std::vector<std::vector<std::uint32_t>> run()
    {
        seed_kmeanspp();
        for (int it = 0; it < 6; ++it)
        {
            assign();
            recentre();
        }
        // Balance the areas with additive weights, recentring now and then.
        for (int it = 0; it < 60; ++it)
        {
            assign();
            double worst = 0.0;
            for (int s = 0; s < k_; ++s)
            {
                const double dev = area_[static_cast<std::size_t>(s)] / mean_ - 1.0;
                worst = std::max(worst, std::abs(dev));
                weights_[static_cast<std::size_t>(s)] += 0.5 * spacing_ * dev;
            }
            if (worst < 0.08)
                break;
            if (it % 15 == 14)
                recentre();
        }
        assign();
        refine();
        if (eject_outliers())
            refine();
        return regions();
    }

private:
    void seed_kmeanspp()
    {
        Random rng(mix64(seed_));
        std::vector<double> d2(nodes_.size(), kInf);
        seeds_.clear();
        // The first seed: area-weighted at random.
        std::uint32_t first = pick(rng, [&](std::size_t i) { return g_.area[nodes_[i]]; });
        seeds_.push_back(nodes_[first]);
        while (static_cast<int>(seeds_.size()) < k_)
        {
            const glm::dvec3 c = g_.centroid[seeds_.back()];
            for (std::size_t i = 0; i < nodes_.size(); ++i)
            {
                const glm::dvec3 d = g_.centroid[nodes_[i]] - c;
                d2[i] = std::min(d2[i], glm::dot(d, d));
            }
            // Seeds (and triangles at a seed's centroid) have d2 = 0: never drawn twice.
            std::uint32_t next =
                pick(rng, [&](std::size_t i) { return g_.area[nodes_[i]] * d2[i]; });
            seeds_.push_back(nodes_[next]);
        }
    }

    // An index into nodes_ drawn with probability proportional to weight(i); the first node
    // with a positive weight when all are zero-sum.
    template <class W>
    std::uint32_t pick(Random& rng, W weight)
    {
        double sum = 0.0;
        for (std::size_t i = 0; i < nodes_.size(); ++i)
            sum += weight(i);
        if (!(sum > 0.0))
        {
            std::vector<std::uint8_t> taken(g_.size(), 0);
            for (std::uint32_t v : seeds_)
                taken[v] = 1;
            for (std::size_t i = 0; i < nodes_.size(); ++i)
                if (!taken[nodes_[i]])
                    return static_cast<std::uint32_t>(i);
            return 0;
        }
        const double target = rng.uniform() * sum;
        double acc = 0.0;
        std::uint32_t last = 0;
        for (std::size_t i = 0; i < nodes_.size(); ++i)
        {
            const double w = weight(i);
            if (w <= 0.0)
                continue;
            acc += w;
            last = static_cast<std::uint32_t>(i);
            if (acc > target)
                return last;
        }
        return last;
    }

    // Multi-source Dijkstra from the seeds, each starting at its weight; a seed's own triangle
    // is never taken by another seed, so no region is empty, and each region is a tree of
    // shortest paths, so it is connected.
    void assign()
    {
        for (std::uint32_t v : nodes_)
        {
            owner_[v] = -1;
            dist_[v] = kInf;
        }
        heap_.clear();
        const double base = *std::min_element(weights_.begin(), weights_.end());
        if (is_seed_.size() != g_.size())
        {
            is_seed_.assign(g_.size(), 0);
            done_.assign(g_.size(), 0);
        }
        for (std::uint32_t v : nodes_)
        {
            is_seed_[v] = 0;
            done_[v] = 0;
        }
        for (int s = 0; s < k_; ++s)
        {
            const std::uint32_t v = seeds_[static_cast<std::size_t>(s)];
            owner_[v] = s;
            dist_[v] = weights_[static_cast<std::size_t>(s)] - base;
            is_seed_[v] = 1;
            heap_.push(dist_[v], v);
        }
        while (!heap_.empty())
        {
            const detail::NodeHeap::Item top = heap_.pop();
            const std::uint32_t v = top.node;
            if (done_[v] || top.dist > dist_[v])
                continue;
            done_[v] = 1;
            const double d = top.dist;
            const std::uint32_t end = g_.offset[v + 1];
            for (std::uint32_t e = g_.offset[v]; e < end; ++e)
            {
                const std::uint32_t u = g_.neighbour[e];
                if (is_seed_[u] || done_[u])
                    continue;
                const double nd = d + g_.weight[e];
                if (nd < dist_[u])
                {
                    dist_[u] = nd;
                    owner_[u] = owner_[v];
                    heap_.push(nd, u);
                }
            }
        }
        area_.assign(static_cast<std::size_t>(k_), 0.0);
        for (std::uint32_t v : nodes_)
            area_[static_cast<std::size_t>(owner_[v])] += g_.area[v];
    }

    // Each seed moves to the triangle of its region nearest the region's area centroid.
    void recentre()
    {
        std::vector<glm::dvec3> sum(static_cast<std::size_t>(k_), glm::dvec3(0.0));
        for (std::uint32_t v : nodes_)
            sum[static_cast<std::size_t>(owner_[v])] += g_.area[v] * g_.centroid[v];
        std::vector<double> best(static_cast<std::size_t>(k_), kInf);
        std::vector<std::uint32_t> chosen = seeds_;
        for (std::uint32_t v : nodes_)
        {
            const auto s = static_cast<std::size_t>(owner_[v]);
            if (!(area_[s] > 0.0))
                continue;
            const glm::dvec3 d = g_.centroid[v] - sum[s] / area_[s];
            const double d2 = glm::dot(d, d);
            if (d2 < best[s])
            {
                best[s] = d2;
                chosen[s] = v;
            }
        }
        seeds_ = chosen;
    }

    // Whether region `s` stays connected without node `t`.
    bool connected_without(int s, std::uint32_t t, std::size_t region_size)
    {
        return cut_.stays_connected_without(g_, owner_, s, t, region_size);
    }

    // The cost of a wisp of area `a`: its squared deviation from the mean, and far more for
    // the part of it beyond 20% (so that outliers come in even at some cost to the others).
    double cost(double a) const
    {
        const double x = a / mean_ - 1.0;
        const double over = std::max(0.0, std::abs(x) - 0.2);
        return x * x + 100.0 * over * over;
    }

    // Boundary triangles move to a neighbouring wisp while that lowers the total cost and both
    // stay connected.
    void refine()
    {
        std::vector<std::size_t> count(static_cast<std::size_t>(k_), 0);
        for (std::uint32_t v : nodes_)
            ++count[static_cast<std::size_t>(owner_[v])];
        for (int pass = 0; pass < 200; ++pass)
        {
            bool moved = false;
            for (std::uint32_t v : nodes_)
            {
                const int from = owner_[v];
                const auto f = static_cast<std::size_t>(from);
                int best_to = -1;
                double best_gain = 1e-12;
                const double a = g_.area[v];
                for (std::uint32_t e = g_.offset[v]; e < g_.offset[v + 1]; ++e)
                {
                    const int to = owner_[g_.neighbour[e]];
                    if (to == from)
                        continue;
                    const auto t = static_cast<std::size_t>(to);
                    const double gain =
                        cost(area_[f]) + cost(area_[t]) - cost(area_[f] - a) - cost(area_[t] + a);
                    if (gain > best_gain)
                    {
                        best_gain = gain;
                        best_to = to;
                    }
                }
                if (best_to < 0 || !connected_without(from, v, count[f]))
                    continue;
                const auto t = static_cast<std::size_t>(best_to);
                owner_[v] = best_to;
                area_[f] -= g_.area[v];
                area_[t] += g_.area[v];
                --count[f];
                ++count[t];
                moved = true;
            }
            if (!moved)
                break;
        }
    }

    struct Transfer
    {
        int from;
        int to;
        std::uint32_t triangle;
    };

    // An ejection chain for the outlier `d` (beyond +-25% of the mean, which single moves
    // cannot fix when every neighbour is as short of triangles as it is): a path of wisps, each
    // handing one boundary triangle to the next (toward `d` when it is too small, away from it
    // when too large), ending at a wisp that can spare (or take) a triangle. Applied when it
    // lowers the total cost; false when there is none.
    bool eject(int d, bool deficient)
    {
        const std::size_t k = static_cast<std::size_t>(k_);
        std::vector<std::vector<std::uint32_t>> members(k);
        for (std::uint32_t v : nodes_)
            members[static_cast<std::size_t>(owner_[v])].push_back(v);
        std::vector<int> parent(k, -2);
        std::vector<std::uint32_t> via(k, 0);
        parent[static_cast<std::size_t>(d)] = -1;
        std::vector<int> frontier{d};
        int end = -1;
        for (int depth = 0; depth < 12 && end < 0 && !frontier.empty(); ++depth)
        {
            std::vector<int> next;
            for (int w : frontier)
            {
                for (std::uint32_t v : members[static_cast<std::size_t>(w)])
                    for (std::uint32_t e = g_.offset[v]; e < g_.offset[v + 1] && end < 0; ++e)
                    {
                        const std::uint32_t u = g_.neighbour[e];
                        const int x = owner_[u];
                        if (x == w || parent[static_cast<std::size_t>(x)] != -2)
                            continue;
                        // Deficient: x gives u to w. Surplus: w gives v to x.
                        const int giver = deficient ? x : w;
                        const std::uint32_t t = deficient ? u : v;
                        const auto gs = static_cast<std::size_t>(giver);
                        if (!connected_without(giver, t, members[gs].size()))
                            continue;
                        parent[static_cast<std::size_t>(x)] = w;
                        via[static_cast<std::size_t>(x)] = t;
                        const double after = deficient
                                                 ? area_[static_cast<std::size_t>(x)] - g_.area[t]
                                                 : area_[static_cast<std::size_t>(x)] + g_.area[t];
                        if (std::abs(after / mean_ - 1.0) <= 0.2)
                            end = x;
                        else
                            next.push_back(x);
                    }
                if (end >= 0)
                    break;
            }
            frontier = std::move(next);
        }
        if (end < 0)
            return false;
        std::vector<Transfer> chain; // from the end of the chain back to d
        for (int x = end; x != d; x = parent[static_cast<std::size_t>(x)])
        {
            const int w = parent[static_cast<std::size_t>(x)];
            const std::uint32_t t = via[static_cast<std::size_t>(x)];
            chain.push_back(deficient ? Transfer{x, w, t} : Transfer{w, x, t});
        }
        // The surplus chain runs away from d: its last transfer is the one at the end.
        if (!deficient)
            std::reverse(chain.begin(), chain.end());
        std::vector<double> area = area_;
        double before = 0.0, after = 0.0;
        std::vector<int> touched;
        for (const Transfer& tr : chain)
        {
            area[static_cast<std::size_t>(tr.from)] -= g_.area[tr.triangle];
            area[static_cast<std::size_t>(tr.to)] += g_.area[tr.triangle];
            touched.push_back(tr.from);
            touched.push_back(tr.to);
        }
        std::sort(touched.begin(), touched.end());
        touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
        for (int w : touched)
        {
            before += cost(area_[static_cast<std::size_t>(w)]);
            after += cost(area[static_cast<std::size_t>(w)]);
        }
        if (!(after < before))
            return false;
        // Applied from the far end, each transfer checked again as it is made.
        std::vector<std::size_t> count(k, 0);
        for (std::uint32_t v : nodes_)
            ++count[static_cast<std::size_t>(owner_[v])];
        bool any = false;
        for (const Transfer& tr : chain)
        {
            const auto f = static_cast<std::size_t>(tr.from);
            const auto t = static_cast<std::size_t>(tr.to);
            if (owner_[tr.triangle] != tr.from ||
                !connected_without(tr.from, tr.triangle, count[f]))
                break;
            owner_[tr.triangle] = tr.to;
            area_[f] -= g_.area[tr.triangle];
            area_[t] += g_.area[tr.triangle];
            --count[f];
            ++count[t];
            any = true;
        }
        return any;
    }

    // Ejection chains for the outliers, worst first, while they help.
    bool eject_outliers()
    {
        bool changed = false;
        std::vector<std::uint8_t> hopeless(static_cast<std::size_t>(k_), 0);
        for (int round = 0; round < 4 * k_; ++round)
        {
            int worst = -1;
            double worst_dev = 0.25;
            for (int s = 0; s < k_; ++s)
            {
                const double dev = std::abs(area_[static_cast<std::size_t>(s)] / mean_ - 1.0);
                if (!hopeless[static_cast<std::size_t>(s)] && dev > worst_dev)
                {
                    worst_dev = dev;
                    worst = s;
                }
            }
            if (worst < 0)
                break;
            if (eject(worst, area_[static_cast<std::size_t>(worst)] < mean_))
                changed = true;
            else
                hopeless[static_cast<std::size_t>(worst)] = 1;
        }
        return changed;
    }

    std::vector<std::vector<std::uint32_t>> regions() const
    {
        std::vector<std::vector<std::uint32_t>> out(static_cast<std::size_t>(k_));
        for (std::uint32_t v : nodes_)
            out[static_cast<std::size_t>(owner_[v])].push_back(v);
        return out;
    }

    const TriangleGraph& g_;
    std::vector<std::uint32_t> nodes_;
    int k_;
    std::uint64_t seed_;
    double total_{0.0};
    double mean_{0.0};
    double spacing_{1.0};
    std::vector<std::uint32_t> seeds_;
    std::vector<double> weights_;
    std::vector<int> owner_;
    std::vector<double> dist_;
    std::vector<double> area_;
    detail::RegionCut cut_;
    detail::NodeHeap heap_;
    std::vector<std::uint8_t> is_seed_;
    std::vector<std::uint8_t> done_;
};

// ---------------------------------------------------------------------------------------------
// Key strands.

glm::dvec3 normalised(const glm::dvec3& v)
{
    const double len = glm::length(v);
    return len > 0.0 && std::isfinite(len) ? v / len : glm::dvec3(0.0);
}

glm::dvec3 tangential(const glm::dvec3& v, const glm::dvec3& n)
{
    return v - glm::dot(v, n) * n;
}

// The point of segment ab at distance `c` from `from`, searching forward from parameter 0;
// false when the segment has none.
bool sphere_exit(const glm::dvec3& from, double c, const glm::dvec3& a, const glm::dvec3& b,
                 glm::dvec3& out)
{
    const glm::dvec3 d = b - a;
    const glm::dvec3 f = a - from;
    const double A = glm::dot(d, d);
    if (!(A > 0.0))
        return false;
    const double B = 2.0 * glm::dot(f, d);
    const double C = glm::dot(f, f) - c * c;
    const double disc = B * B - 4.0 * A * C;
    if (disc < 0.0)
        return false;
    const double t = (-B + std::sqrt(disc)) / (2.0 * A);
    if (t < 0.0 || t > 1.0)
        return false;
    out = a + t * d;
    return true;
}

} // namespace

// ---------------------------------------------------------------------------------------------

const char* to_string(PartingPreset p)
{
    switch (p)
    {
    case PartingPreset::None:
        return "none";
    case PartingPreset::Centre:
        return "centre";
    case PartingPreset::Left:
        return "left";
    case PartingPreset::Right:
        return "right";
    }
    return "none";
}

PartingPreset parse_parting_preset(const std::string& text)
{
    if (text == "none")
        return PartingPreset::None;
    if (text == "centre" || text == "center")
        return PartingPreset::Centre;
    if (text == "left")
        return PartingPreset::Left;
    if (text == "right")
        return PartingPreset::Right;
    throw InvalidInputException("parting: \"" + text +
                                "\" is not one of centre, left, right, none");
}

glm::dvec3 parse_flow(const std::string& text)
{
    if (text == "down")
        return {0.0, -1.0, 0.0};
    if (text == "back")
        return {0.0, 0.0, -1.0};
    if (text == "forward")
        return {0.0, 0.0, 1.0};
    std::vector<double> v;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ','))
    {
        try
        {
            std::size_t used = 0;
            const double x = std::stod(item, &used);
            if (used != item.size())
                throw InvalidInputException("");
            v.push_back(x);
        }
        catch (const std::exception&)
        {
            v.clear();
            break;
        }
    }
    const auto bad = [&] {
        return InvalidInputException("flow: \"" + text +
                                     "\" is not back, forward, down or a vector X,Y,Z");
    };
    if (v.size() != 3)
        throw bad();
    const glm::dvec3 f{v[0], v[1], v[2]};
    if (!std::isfinite(f.x) || !std::isfinite(f.y) || !std::isfinite(f.z))
        throw bad();
    const glm::dvec3 n = normalised(f);
    if (n == glm::dvec3(0.0))
        throw InvalidInputException("flow: the vector \"" + text + "\" has no direction");
    return n;
}

void validate_fill_options(const FillOptions& o)
{
    if (o.wisps < 1)
        throw InvalidInputException("fill: the number of wisps must be at least 1, got " +
                                    std::to_string(o.wisps));
    if (!std::isfinite(o.length_cm) || o.length_cm <= 0.0 || o.length_cm > 1000.0)
        throw InvalidInputException("fill: the length must be in (0, 1000] cm, got " +
                                    format_number(o.length_cm));
    if (o.control_points != 0 &&
        (o.control_points < 2 || o.control_points > static_cast<int>(max_control_points)))
        throw InvalidInputException("fill: a key strand needs 2 to " +
                                    std::to_string(max_control_points) + " control points, got " +
                                    std::to_string(o.control_points));
    const auto weight = [](double w, const char* name) {
        if (!std::isfinite(w) || w < 0.0 || w > 100.0)
            throw InvalidInputException(std::string("fill: the ") + name +
                                        " weight must be in [0, 100], got " + format_number(w));
    };
    weight(o.gravity_weight, "gravity");
    weight(o.parting_weight, "parting");
    weight(o.flow_weight, "flow");
    if (!std::isfinite(o.margin_cm) || o.margin_cm < 0.0 || o.margin_cm > 100.0)
        throw InvalidInputException("fill: the margin must be in [0, 100] cm, got " +
                                    format_number(o.margin_cm));
    if (!std::isfinite(o.flow.x) || !std::isfinite(o.flow.y) || !std::isfinite(o.flow.z))
        throw InvalidInputException("fill: the flow direction is not finite");
    for (std::size_t i = 0; i < o.parting_line.size(); ++i)
    {
        const glm::dvec3& p = o.parting_line[i];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw InvalidInputException("fill: parting line point " + std::to_string(i) +
                                        " is not finite");
    }
    if (o.parting_line.size() == 1)
        throw InvalidInputException("fill: a parting line needs at least 2 points");
    if (!std::isfinite(o.min_piece_fraction) || o.min_piece_fraction < 0.0 ||
        o.min_piece_fraction > 1.0)
        throw InvalidInputException("fill: the smallest piece to fill must be in [0, 1] of a "
                                    "wisp's area, got " +
                                    format_number(o.min_piece_fraction));
}

ScalpPartition partition_scalp(const Head& head, const std::vector<std::uint32_t>& triangles,
                               int count, std::uint64_t seed)
{
    if (triangles.empty())
        throw InvalidInputException("fill: there are no scalp triangles to fill");
    if (count < 1)
        throw InvalidInputException("fill: the number of wisps must be at least 1, got " +
                                    std::to_string(count));
    if (static_cast<std::size_t>(count) > triangles.size())
        throw InvalidInputException("fill: " + std::to_string(count) + " wisps on " +
                                    std::to_string(triangles.size()) +
                                    " scalp triangles; a wisp needs at least one triangle");
    std::vector<std::uint32_t> sorted = triangles;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 0; i < sorted.size(); ++i)
    {
        if (sorted[i] >= head.mesh().triangle_count() || !head.is_scalp(sorted[i]))
            throw InvalidInputException("fill: triangle " + std::to_string(sorted[i]) +
                                        " is not on the scalp");
        if (i > 0 && sorted[i] == sorted[i - 1])
            throw InvalidInputException("fill: triangle " + std::to_string(sorted[i]) +
                                        " is listed twice");
    }

    const TriangleGraph g = detail::build_triangle_graph(head, sorted);
    int pieces = 0;
    const std::vector<int> comp = detail::graph_components(g, pieces);
    std::vector<std::vector<std::uint32_t>> nodes(static_cast<std::size_t>(pieces));
    std::vector<double> piece_area(static_cast<std::size_t>(pieces), 0.0);
    for (std::size_t v = 0; v < g.size(); ++v)
    {
        nodes[static_cast<std::size_t>(comp[v])].push_back(static_cast<std::uint32_t>(v));
        piece_area[static_cast<std::size_t>(comp[v])] += g.area[v];
    }
    std::vector<std::size_t> piece_size(nodes.size());
    for (std::size_t c = 0; c < nodes.size(); ++c)
        piece_size[c] = nodes[c].size();
    const std::vector<int> k = detail::allocate_wisps(piece_area, piece_size, count);

    // Pieces are independent: partitioned in parallel, each from its own seed, kept in order.
    std::vector<std::vector<std::vector<std::uint32_t>>> parts(nodes.size());
    tbb::parallel_for(std::size_t(0), nodes.size(), [&](std::size_t c) {
        if (k[c] == 0)
            return;
        PiecePartition piece(g, nodes[c], k[c], mix64(seed ^ mix64(c + 1)));
        parts[c] = piece.run();
    });

    ScalpPartition out;
    out.components = pieces;
    for (std::size_t c = 0; c < parts.size(); ++c)
        for (std::vector<std::uint32_t>& region : parts[c])
        {
            if (region.empty())
                continue;
            double area = 0.0;
            glm::dvec3 centre(0.0);
            for (std::uint32_t v : region)
            {
                area += g.area[v];
                centre += g.area[v] * g.centroid[v];
            }
            if (area > 0.0)
                centre /= area;
            else
                centre = g.centroid[region.front()];
            std::uint32_t root = region.front();
            double best = kInf;
            for (std::uint32_t v : region)
            {
                const glm::dvec3 d = g.centroid[v] - centre;
                // A zero-area triangle cannot root a strand well: prefer any other.
                const double d2 = glm::dot(d, d) + (g.area[v] > 0.0 ? 0.0 : 1e300);
                if (d2 < best)
                {
                    best = d2;
                    root = v;
                }
            }
            std::vector<std::uint32_t> tris;
            tris.reserve(region.size());
            tris.push_back(g.triangle[root]);
            for (std::uint32_t v : region)
                if (v != root)
                    tris.push_back(g.triangle[v]);
            std::sort(tris.begin() + 1, tris.end());
            out.wisps.push_back(std::move(tris));
            out.areas.push_back(area);
        }
    return out;
}

std::vector<glm::dvec3> parting_line(const Head& head, PartingPreset preset)
{
    if (preset == PartingPreset::None)
        return {};
    const TriangleMesh& mesh = head.mesh();
    glm::dvec3 lo(kInf), hi(-kInf);
    for (std::uint32_t t : head.scalp_triangles())
        for (std::uint32_t v : mesh.triangles[t])
        {
            lo = glm::min(lo, mesh.positions[v]);
            hi = glm::max(hi, mesh.positions[v]);
        }
    const double x_mid = head.symmetry_plane().point.x;
    const double half_width = 0.5 * (hi.x - lo.x);
    double x = x_mid;
    if (preset == PartingPreset::Left)
        x = x_mid + half_width / 3.0;
    else if (preset == PartingPreset::Right)
        x = x_mid - half_width / 3.0;
    // From the front of the scalp back to a little behind its middle (the crown), each point
    // the scalp point closest to one high above the head.
    const double above = hi.y + (hi.y - lo.y);
    std::vector<glm::dvec3> out;
    const int steps = 12;
    for (int i = 0; i <= steps; ++i)
    {
        const double f = static_cast<double>(i) / steps;
        const double z = hi.z - (0.05 + 0.55 * f) * (hi.z - lo.z);
        const glm::dvec3 q = head.closest_scalp_point({x, above, z}).position;
        if (out.empty() || q != out.back())
            out.push_back(q);
    }
    if (out.size() < 2)
        return {};
    return out;
}

std::vector<glm::dvec3> parting_line_from_triangles(const Head& head,
                                                    const std::vector<std::uint32_t>& triangles)
{
    const TriangleMesh& mesh = head.mesh();
    std::vector<std::uint32_t> tris = triangles;
    std::sort(tris.begin(), tris.end());
    tris.erase(std::unique(tris.begin(), tris.end()), tris.end());
    for (std::uint32_t t : tris)
        if (t >= mesh.triangles.size())
            throw InvalidInputException("parting line: triangle " + std::to_string(t) +
                                        " is out of range (the head has " +
                                        std::to_string(mesh.triangles.size()) + " triangles)");
    if (tris.size() < 2)
        throw InvalidInputException("parting line: it needs at least 2 distinct triangles, got " +
                                    std::to_string(tris.size()));
    // Area-weighted mean and covariance of the centroids (a triangle of zero area weighs as a
    // point of a tiny one, so that a strip of slivers still counts).
    std::vector<glm::dvec3> c(tris.size());
    std::vector<double> w(tris.size());
    double total = 0.0;
    glm::dvec3 mean(0.0);
    for (std::size_t i = 0; i < tris.size(); ++i)
    {
        c[i] = triangle_centroid(mesh, tris[i]);
        w[i] = std::max(head.triangle_areas()[tris[i]], 1e-300);
        total += w[i];
        mean += w[i] * c[i];
    }
    mean /= total;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < tris.size(); ++i)
    {
        const Eigen::Vector3d d(c[i].x - mean.x, c[i].y - mean.y, c[i].z - mean.z);
        cov += (w[i] / total) * d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    const Eigen::Vector3d e = eig.eigenvectors().col(2); // the largest eigenvalue's
    glm::dvec3 axis(e.x(), e.y(), e.z());
    const double spread = std::sqrt(std::max(eig.eigenvalues()(2), 0.0));
    const double cm = head.units().cm_per_unit;
    if (!(spread * cm > 1e-6))
        throw InvalidInputException("parting line: the " + std::to_string(tris.size()) +
                                    " triangles' centroids are all at one place, not along a line");
    const double tie = 1e-9;
    if (std::abs(axis.z) > tie ? axis.z < 0.0
                               : (std::abs(axis.y) > tie ? axis.y < 0.0 : axis.x < 0.0))
        axis = -axis;
    std::vector<double> t(tris.size());
    double lo = kInf, hi = -kInf;
    for (std::size_t i = 0; i < tris.size(); ++i)
    {
        t[i] = glm::dot(c[i] - mean, axis);
        lo = std::min(lo, t[i]);
        hi = std::max(hi, t[i]);
    }
    const int bins = std::clamp(static_cast<int>(std::lround((hi - lo) * cm)), 2, 64);
    std::vector<glm::dvec3> sum(static_cast<std::size_t>(bins), glm::dvec3(0.0));
    std::vector<double> weight(static_cast<std::size_t>(bins), 0.0);
    for (std::size_t i = 0; i < tris.size(); ++i)
    {
        const int b = std::min(bins - 1, static_cast<int>((t[i] - lo) / (hi - lo) * bins));
        sum[static_cast<std::size_t>(b)] += w[i] * c[i];
        weight[static_cast<std::size_t>(b)] += w[i];
    }
    std::vector<glm::dvec3> out;
    for (int b = 0; b < bins; ++b)
    {
        const auto k = static_cast<std::size_t>(b);
        if (weight[k] <= 0.0)
            continue;
        const glm::dvec3 q = head.closest_scalp_point(sum[k] / weight[k]).position;
        if (out.empty() || q != out.back())
            out.push_back(q);
    }
    if (out.size() < 2)
        throw InvalidInputException("parting line: the triangles make a single point on the scalp");
    return out;
}

CombField::CombField(const Head& head, const FillOptions& options) : options_(options)
{
    validate_fill_options(options);
    parting_ = options.parting_line.size() >= 2 ? options.parting_line
                                                : parting_line(head, options.parting);
    flow_ = normalised(options.flow);
    const TriangleMesh& mesh = head.mesh();
    glm::dvec3 lo(kInf), hi(-kInf), centre(0.0);
    double area = 0.0;
    for (std::uint32_t t : head.scalp_triangles())
    {
        for (std::uint32_t v : mesh.triangles[t])
        {
            lo = glm::min(lo, mesh.positions[v]);
            hi = glm::max(hi, mesh.positions[v]);
        }
        centre += head.triangle_areas()[t] * triangle_centroid(mesh, t);
        area += head.triangle_areas()[t];
    }
    crown_ = area > 0.0 ? centre / area : 0.5 * (lo + hi);
    falloff_ = std::max(0.2 * glm::length(hi - lo), 1e-12);
}

glm::dvec3 CombField::direction(const glm::dvec3& p, const glm::dvec3& normal) const
{
    glm::dvec3 d =
        options_.gravity_weight * glm::dvec3(0.0, -1.0, 0.0) + options_.flow_weight * flow_;
    // Away from the crown, a little: no parting still parts at the top.
    glm::dvec3 radial = p - crown_;
    radial.y = 0.0;
    d += 0.25 * normalised(radial);
    if (parting_.size() >= 2 && options_.parting_weight > 0.0)
    {
        double best = kInf;
        glm::dvec3 away(0.0);
        for (std::size_t i = 0; i + 1 < parting_.size(); ++i)
        {
            const glm::dvec3 a = parting_[i];
            const glm::dvec3 ab = parting_[i + 1] - a;
            const double len2 = glm::dot(ab, ab);
            const double t = len2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
            const glm::dvec3 q = a + t * ab;
            const double dist = glm::length(p - q);
            if (dist < best)
            {
                best = dist;
                glm::dvec3 v = p - q;
                // Inside a segment: straight across it, not along it.
                if (t > 0.0 && t < 1.0 && len2 > 0.0)
                    v -= (glm::dot(v, ab) / len2) * ab;
                away = normalised(tangential(v, normal));
            }
        }
        const double r = best / falloff_;
        d += options_.parting_weight / (1.0 + r * r) * away;
    }
    return d;
}

int fill_control_point_count(double length_cm, int minimum)
{
    const double per = std::ceil(length_cm / 1.5) + 1.0;
    const double n = std::max(static_cast<double>(std::max(minimum, 2)), per);
    return static_cast<int>(std::min(n, static_cast<double>(max_control_points)));
}

std::vector<ControlPoint> comb_key_strand(const Head& head, const CombField& field,
                                          std::uint32_t root_triangle, double length_cm,
                                          int control_points, double margin_cm,
                                          const DistributionParams& params)
{
    if (control_points < 2 || control_points > static_cast<int>(max_control_points))
        throw InvalidInputException("fill: a key strand needs 2 to " +
                                    std::to_string(max_control_points) + " control points");
    if (!(length_cm > 0.0) || !std::isfinite(length_cm))
        throw InvalidInputException("fill: the length must be > 0 cm");
    const HeadVolume& volume = head.volume();
    const double length = to_head_units(length_cm, head.units());
    const double margin = to_head_units(margin_cm, head.units());
    const double chord = length / (control_points - 1);
    // Steps of a third of a chord, and no longer than half a centimetre.
    const double step = std::min(chord / 3.0, to_head_units(0.5, head.units()));
    const double near = std::max(4.0 * margin, to_head_units(1.0, head.units()));

    const glm::dvec3 root = triangle_centroid(head.mesh(), root_triangle);
    const glm::dvec3 root_normal = normalised(triangle_normal(head.mesh(), root_triangle));

    // The trace. One query a step: the query of the step's end both pushes it out (as
    // volume.push_out(end, margin) does) and gives the normal for the next step.
    std::vector<glm::dvec3> trace{root};
    glm::dvec3 p = root;
    HeadDistance hd{root, root_normal, 0.0};
    glm::dvec3 heading = normalised(tangential(field.direction(root, root_normal), root_normal));
    if (heading == glm::dvec3(0.0))
        heading = normalised(tangential(glm::dvec3(0.0, -1.0, 0.0), root_normal));
    if (heading == glm::dvec3(0.0))
        heading = root_normal;
    double travelled = 0.0;
    const double wanted = 1.05 * length + 2.0 * step;
    int guard = 0;
    while (travelled < wanted && guard++ < 100000)
    {
        const glm::dvec3 n = hd.normal;
        glm::dvec3 d = field.direction(p, n);
        if (hd.signed_distance < near)
        {
            // Along the surface; leaving the root, lifted off it, less and less over the
            // first chord.
            const double lift = std::max(0.0, 1.0 - travelled / chord);
            d = normalised(tangential(d, n)) + 0.8 * lift * n;
        }
        d = normalised(d);
        if (d == glm::dvec3(0.0))
            d = heading;
        const glm::dvec3 turned = normalised(0.5 * heading + 0.5 * d);
        heading = turned == glm::dvec3(0.0) ? d : turned;
        glm::dvec3 next = p + step * heading;
        // The signed distance changes by at most the step: far from the head, no query.
        if (hd.signed_distance - step >= near)
            hd.signed_distance -= step;
        else
        {
            hd = volume.query(next);
            if (hd.signed_distance < margin)
                next = hd.closest + margin * hd.normal;
        }
        const double moved = glm::length(next - p);
        if (!(moved > 1e-3 * step))
            break; // pushed back where it was: nowhere to go
        travelled += moved;
        p = next;
        trace.push_back(p);
    }

    // Equal chords along the trace; past its end, straight on.
    std::vector<glm::dvec3> points{root};
    std::size_t seg = 0;
    while (static_cast<int>(points.size()) < control_points)
    {
        const glm::dvec3 from = points.back();
        glm::dvec3 hit;
        bool found = false;
        for (; seg + 1 < trace.size(); ++seg)
            if (sphere_exit(from, chord, trace[seg], trace[seg + 1], hit))
            {
                found = true;
                break;
            }
        if (!found)
        {
            const glm::dvec3 dir = points.size() >= 2
                                       ? normalised(points.back() - points[points.size() - 2])
                                       : heading;
            hit = from + chord * dir;
            seg = trace.size();
        }
        points.push_back(hit);
    }

    // The spline between the control points must stay outside too: where a sample dips in,
    // the control points around it go out further.
    const int samples = std::max(params.samples_per_segment, 1);
    for (int round = 0; round < 12; ++round)
    {
        const CatmullRomSpline spline(points, params.parameterization);
        bool pushed = false;
        for (std::size_t s = 0; s < spline.segment_count(); ++s)
            for (int k = 1; k <= samples; ++k)
            {
                const glm::dvec3 q = spline.evaluate(s, static_cast<double>(k) / samples);
                const HeadDistance at = volume.query(q);
                if (at.signed_distance >= 0.25 * margin)
                    continue;
                const double by = margin - at.signed_distance;
                for (std::size_t i : {s, s + 1})
                    if (i >= 1)
                        points[i] += by * at.normal;
                pushed = true;
            }
        if (!pushed)
            break;
    }

    std::vector<ControlPoint> out;
    out.reserve(points.size());
    for (const glm::dvec3& q : points)
        out.push_back(ControlPoint{q, {1.0, 0.0, 0.0, 0.0}});
    out[0].position = root;
    return out;
}

std::vector<Wisp> fill_wisps(const StyleDocument& doc, const Head& head, const FillOptions& options,
                             FillMode mode)
{
    validate_fill_options(options);
    std::vector<std::uint32_t> scalp = doc.scalp.empty() ? head.scalp_triangles() : doc.scalp;
    if (mode == FillMode::FreeScalp)
    {
        std::set<std::uint32_t> used;
        for (const Wisp& w : doc.wisps)
            used.insert(w.triangles.begin(), w.triangles.end());
        scalp.erase(std::remove_if(scalp.begin(), scalp.end(),
                                   [&](std::uint32_t t) { return used.count(t) != 0; }),
                    scalp.end());
        if (scalp.empty())
            throw InvalidInputException("fill: every scalp triangle already has a wisp");
    }
    if (options.min_piece_fraction > 0.0 && mode == FillMode::ReplaceAll)
    {
        // Pieces too small for a wisp of near-mean area stay bare (the largest never does).
        // Not the free scalp's: its pieces are the gaps between the user's wisps, to be filled.
        const detail::TriangleGraph graph = detail::build_triangle_graph(head, scalp);
        int pieces = 0;
        const std::vector<int> piece = detail::graph_components(graph, pieces);
        if (pieces > 1)
        {
            std::vector<double> area(static_cast<std::size_t>(pieces), 0.0);
            double total = 0.0;
            for (std::size_t i = 0; i < scalp.size(); ++i)
            {
                area[static_cast<std::size_t>(piece[i])] += graph.area[i];
                total += graph.area[i];
            }
            const auto largest =
                static_cast<int>(std::max_element(area.begin(), area.end()) - area.begin());
            const double least = options.min_piece_fraction * total / options.wisps;
            std::vector<std::uint32_t> kept;
            for (std::size_t i = 0; i < scalp.size(); ++i)
                if (piece[i] == largest || area[static_cast<std::size_t>(piece[i])] >= least)
                    kept.push_back(scalp[i]);
            scalp = std::move(kept);
        }
    }
    const ScalpPartition part = partition_scalp(head, scalp, options.wisps, options.seed);
    const CombField field(head, options);
    const int points =
        options.control_points > 0
            ? options.control_points
            : fill_control_point_count(options.length_cm, doc.defaults.new_wisp_control_points);

    std::uint32_t next_id = mode == FillMode::ReplaceAll ? 1 : doc.next_wisp_id();
    std::vector<Wisp> wisps(part.wisps.size());
    for (std::size_t i = 0; i < wisps.size(); ++i)
    {
        Wisp& w = wisps[i];
        w.id = next_id++;
        w.name = "fill " + std::to_string(w.id);
        w.colour = detail::numbered_wisp_colour(i);
        w.triangles = part.wisps[i];
        w.params = doc.defaults.params;
        w.seed = 0;
    }
    // Key strands are independent of one another: traced in parallel, each into its own slot.
    tbb::parallel_for(std::size_t(0), wisps.size(), [&](std::size_t i) {
        wisps[i].control_points =
            comb_key_strand(head, field, wisps[i].triangles.front(), options.length_cm, points,
                            options.margin_cm, wisps[i].params);
    });
    return wisps;
}

void fill_document(StyleDocument& doc, const Head& head, const FillOptions& options, FillMode mode)
{
    std::vector<Wisp> wisps = fill_wisps(doc, head, options, mode);
    if (mode == FillMode::ReplaceAll)
        doc.wisps = std::move(wisps);
    else
        for (Wisp& w : wisps)
            doc.wisps.push_back(std::move(w));
}

FillReport measure_fill(const Head& head, const std::vector<std::uint32_t>& scalp,
                        const std::vector<Wisp>& wisps)
{
    FillReport r;
    const auto& areas = head.triangle_areas();
    std::vector<int> uses(head.mesh().triangle_count(), 0);
    std::vector<std::uint8_t> on_scalp(head.mesh().triangle_count(), 0);
    for (std::uint32_t t : scalp)
    {
        on_scalp[t] = 1;
        r.scalp_area += areas[t];
    }
    std::vector<double> wisp_area;
    for (const Wisp& w : wisps)
    {
        double a = 0.0;
        for (std::uint32_t t : w.triangles)
        {
            if (uses[t]++ == 1)
                ++r.shared_triangles;
            a += areas[t];
        }
        wisp_area.push_back(a);
    }
    for (std::uint32_t t : scalp)
        if (uses[t] > 0)
            r.covered_area += areas[t];
    if (!wisp_area.empty())
    {
        double sum = 0.0;
        for (double a : wisp_area)
            sum += a;
        r.mean_area = sum / static_cast<double>(wisp_area.size());
        const auto [lo, hi] = std::minmax_element(wisp_area.begin(), wisp_area.end());
        r.min_area_ratio = *lo / r.mean_area;
        r.max_area_ratio = *hi / r.mean_area;
    }
    // Connectivity of each wisp over shared edges.
    for (const Wisp& w : wisps)
    {
        std::vector<std::uint32_t> tris = w.triangles;
        std::sort(tris.begin(), tris.end());
        tris.erase(std::unique(tris.begin(), tris.end()), tris.end());
        const TriangleGraph g = detail::build_triangle_graph(head, tris);
        int pieces = 0;
        detail::graph_components(g, pieces);
        if (pieces != 1)
            ++r.disconnected_wisps;
    }
    std::vector<double> min_distance(wisps.size(), kInf);
    const HeadVolume& volume = head.volume();
    tbb::parallel_for(std::size_t(0), wisps.size(), [&](std::size_t i) {
        std::vector<glm::dvec3> pts;
        for (const ControlPoint& c : wisps[i].control_points)
            pts.push_back(c.position);
        const CatmullRomSpline spline(pts, wisps[i].params.parameterization);
        const int samples_per_segment = std::max(wisps[i].params.samples_per_segment, 1);
        for (std::size_t s = 0; s < spline.segment_count(); ++s)
            for (int k = s == 0 ? 1 : 0; k <= samples_per_segment; ++k)
                min_distance[i] = std::min(
                    min_distance[i],
                    volume.signed_distance(spline.evaluate(
                        s, static_cast<double>(k) / static_cast<double>(samples_per_segment))));
    });
    r.min_key_strand_distance = kInf;
    for (double d : min_distance)
        r.min_key_strand_distance = std::min(r.min_key_strand_distance, d);
    return r;
}

} // namespace hair
