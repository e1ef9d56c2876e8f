#include "hair/fit/style_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <numeric>
#include <string>
#include <utility>

#include <Eigen/Dense>
#include <glm/geometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "base/parallel.h"
#include "geometry/triangle_graph.h"
#include "hair/analysis/hair_compare.h"
#include "hair/base/errors.h"
#include "hair/base/random.h"
#include "hair/base/text.h"
#include "hair/base/units.h"
#include "hair/geometry/catmull_rom.h"
#include "hair/style/style_editing.h"

namespace hair {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// The generator's length law: L / K = 0.95 + length_sd Z, |length_sd Z| <= 0.05.
constexpr double kLengthMean = 0.95;
constexpr double kLengthHalfWidth = 0.05;
constexpr double kMaxDensity = 2000.0;

// ---------------------------------------------------------------------------------------------
// Polylines.

glm::dvec3 point_of(const float* p, std::uint32_t j)
{
    return {p[3 * j], p[3 * j + 1], p[3 * j + 2]};
}

// A polyline's length: its chords summed in double from the float32 points, as resample_strands
// measures it.
double polyline_length(const float* p, std::uint32_t n)
{
    double length = 0.0;
    for (std::uint32_t j = 0; j + 1 < n; ++j)
    {
        const double dx = double{p[3 * j + 3]} - p[3 * j], dy = double{p[3 * j + 4]} - p[3 * j + 1],
                     dz = double{p[3 * j + 5]} - p[3 * j + 2];
        length += std::sqrt(dx * dx + dy * dy + dz * dz);
    }
    return length;
}

// The points of a float polyline at the ascending arc lengths `arcs` that it reaches (at most its
// length), relative to its first point; returns how many it reaches.
std::size_t points_at_arcs(const float* p, std::uint32_t n, double length, const double* arcs,
                           std::size_t count, glm::dvec3* out)
{
    const glm::dvec3 root = point_of(p, 0);
    std::uint32_t j = 0;
    double start = 0.0;
    double c = n > 1 ? glm::length(point_of(p, 1) - root) : 0.0;
    std::size_t i = 0;
    for (; i < count && arcs[i] <= length; ++i)
    {
        const double t = arcs[i];
        while (j + 2 < n && start + c < t)
        {
            start += c;
            ++j;
            c = glm::length(point_of(p, j + 1) - point_of(p, j));
        }
        const glm::dvec3 a = point_of(p, j);
        const glm::dvec3 b = n > 1 ? point_of(p, j + 1) : a;
        const double f = c > 0.0 ? std::clamp((t - start) / c, 0.0, 1.0) : 0.0;
        out[i] = a + f * (b - a) - root;
    }
    return i;
}

std::vector<double> cumulative_lengths(const std::vector<glm::dvec3>& pts)
{
    std::vector<double> cum(pts.size(), 0.0);
    for (std::size_t i = 1; i < pts.size(); ++i)
        cum[i] = cum[i - 1] + glm::length(pts[i] - pts[i - 1]);
    return cum;
}

// The polyline at `count` equally spaced arc length fractions of its length (the first and last
// points exactly).
std::vector<glm::dvec3> resample_uniform(const std::vector<glm::dvec3>& pts, std::size_t count)
{
    const std::vector<double> cum = cumulative_lengths(pts);
    const double total = cum.back();
    std::vector<glm::dvec3> out(count);
    std::size_t j = 0;
    for (std::size_t i = 0; i < count; ++i)
    {
        if (i == 0 || !(total > 0.0))
        {
            out[i] = pts.front();
            continue;
        }
        if (i + 1 == count)
        {
            out[i] = pts.back();
            continue;
        }
        const double t = total * static_cast<double>(i) / static_cast<double>(count - 1);
        while (j + 2 < pts.size() && cum[j + 1] < t)
            ++j;
        const double c = cum[j + 1] - cum[j];
        const double f = c > 0.0 ? std::clamp((t - cum[j]) / c, 0.0, 1.0) : 0.0;
        out[i] = pts[j] + f * (pts[j + 1] - pts[j]);
    }
    return out;
}

// The direction of a polyline's last chord that has a length (zero when it has none).
glm::dvec3 last_direction(const std::vector<glm::dvec3>& pts)
{
    for (std::size_t i = pts.size(); i-- > 1;)
    {
        const glm::dvec3 d = pts[i] - pts[i - 1];
        const double len = glm::length(d);
        if (len > 0.0)
            return d / len;
    }
    return glm::dvec3(0.0);
}

// The polyline cut at arc length `length`, or continued straight along its last chord to it.
std::vector<glm::dvec3> with_length(const std::vector<glm::dvec3>& pts, double length)
{
    const std::vector<double> cum = cumulative_lengths(pts);
    std::vector<glm::dvec3> out;
    if (length >= cum.back())
    {
        out = pts;
        const double more = length - cum.back();
        if (more > 0.0)
            out.push_back(pts.back() + more * last_direction(pts));
        return out;
    }
    out.push_back(pts[0]);
    for (std::size_t i = 1; i < pts.size(); ++i)
    {
        if (cum[i] < length)
        {
            out.push_back(pts[i]);
            continue;
        }
        const double c = cum[i] - cum[i - 1];
        const double f = c > 0.0 ? (length - cum[i - 1]) / c : 0.0;
        out.push_back(pts[i - 1] + f * (pts[i] - pts[i - 1]));
        break;
    }
    return out;
}

// ---------------------------------------------------------------------------------------------
// Key strands.

// Uniform Catmull-Rom weights of control points 0..m-1 at global parameter u (the phantom end
// points folded in) in `row`, and (when given) the weights of the first and second derivatives
// with respect to u.
void basis_row(double u, std::size_t m, double* row, double* d1 = nullptr, double* d2 = nullptr)
{
    std::fill(row, row + m, 0.0);
    if (d1)
        std::fill(d1, d1 + m, 0.0);
    if (d2)
        std::fill(d2, d2 + m, 0.0);
    const std::size_t s = std::min(static_cast<std::size_t>(std::max(u, 0.0)), m - 2);
    const double t = u - static_cast<double>(s);
    const double t2 = t * t, t3 = t2 * t;
    const double b[4] = {0.5 * (-t + 2 * t2 - t3), 0.5 * (2 - 5 * t2 + 3 * t3),
                         0.5 * (t + 4 * t2 - 3 * t3), 0.5 * (-t2 + t3)};
    const double db[4] = {0.5 * (-1 + 4 * t - 3 * t2), 0.5 * (-10 * t + 9 * t2),
                          0.5 * (1 + 8 * t - 9 * t2), 0.5 * (-2 * t + 3 * t2)};
    const double ddb[4] = {0.5 * (4 - 6 * t), 0.5 * (-10 + 18 * t), 0.5 * (8 - 18 * t),
                           0.5 * (-2 + 6 * t)};
    const auto last = static_cast<std::int64_t>(m) - 1;
    const auto add = [&](double* out, std::int64_t idx, double w) {
        if (idx < 0)
        { // phantom 2 P0 - P1
            out[0] += 2 * w;
            out[1] -= w;
        }
        else if (idx > last)
        { // phantom 2 P(m-1) - P(m-2)
            out[last] += 2 * w;
            out[last - 1] -= w;
        }
        else
            out[idx] += w;
    };
    for (int k = 0; k < 4; ++k)
    {
        const std::int64_t idx = static_cast<std::int64_t>(s) - 1 + k;
        add(row, idx, b[k]);
        if (d1)
            add(d1, idx, db[k]);
        if (d2)
            add(d2, idx, ddb[k]);
    }
}

SampledCurve sampled_key(const std::vector<glm::dvec3>& control_points, int samples_per_segment)
{
    return sample_curve(CatmullRomSpline(control_points, Parameterization::Uniform),
                        samples_per_segment);
}

double rms_between(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b)
{
    double sum = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i)
    {
        const glm::dvec3 d = a[i] - b[i];
        sum += glm::dot(d, d);
    }
    return std::sqrt(sum / static_cast<double>(a.size()));
}

// Least squares of m control points (the first fixed at target[0]) to `target`'s points: first
// their distances, with parameters in proportion to arc length; then, alternately, each point's
// parameter moved to its foot on the spline (Newton's method on (S(u) - T) . S'(u) = 0; the ends
// stay at the ends) and a Gauss-Newton step of the squared distance to the spline's tangent
// lines, with a twentieth of the distance along them (squared distance minimisation: it converges
// in a few steps where correcting the parameters of plain distances creeps). Up to 16 steps,
// while the key strand, sampled as the generator samples it, comes nearer `target` (RMS at
// matched arc length fractions); returns the nearest.
std::vector<glm::dvec3> solve_control_points(const std::vector<glm::dvec3>& target, std::size_t m,
                                             int samples_per_segment)
{
    const std::size_t n = target.size();
    const std::vector<double> cum = cumulative_lengths(target);
    std::vector<double> u(n);
    for (std::size_t j = 0; j < n; ++j)
        u[j] = cum[j] / cum.back() * static_cast<double>(m - 1);
    std::vector<double> row(m), d1(m), d2(m);

    std::vector<glm::dvec3> cps(m, target[0]);
    {
        Eigen::MatrixXd a(n, m - 1);
        Eigen::MatrixXd b(n, 3);
        for (std::size_t j = 0; j < n; ++j)
        {
            basis_row(u[j], m, row.data());
            for (std::size_t k = 1; k < m; ++k)
                a(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(k - 1)) = row[k];
            for (int c = 0; c < 3; ++c)
                b(static_cast<Eigen::Index>(j), c) = target[j][c] - row[0] * target[0][c];
        }
        const Eigen::MatrixXd x = a.colPivHouseholderQr().solve(b);
        for (std::size_t k = 1; k < m; ++k)
            for (int c = 0; c < 3; ++c)
                cps[k][c] = x(static_cast<Eigen::Index>(k - 1), c);
    }
    const auto finite = [](const std::vector<glm::dvec3>& p) {
        return std::all_of(p.begin(), p.end(), [](const glm::dvec3& q) {
            return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
        });
    };
    const auto rms_of = [&](const std::vector<glm::dvec3>& p) {
        return rms_between(resample_uniform(sampled_key(p, samples_per_segment).positions, n),
                           target);
    };
    std::vector<glm::dvec3> best;
    double best_rms = kInf;
    if (finite(cps))
    {
        best = cps;
        best_rms = rms_of(cps);
    }
    const auto unknowns = static_cast<Eigen::Index>(3 * (m - 1));
    constexpr double along = 0.05;
    for (int step = 0; step < 16 && !best.empty(); ++step)
    {
        for (std::size_t j = 1; j + 1 < n; ++j)
            for (int newton = 0; newton < 2; ++newton)
            {
                basis_row(u[j], m, row.data(), d1.data(), d2.data());
                glm::dvec3 p(0.0), dp(0.0), ddp(0.0);
                for (std::size_t k = 0; k < m; ++k)
                {
                    p += row[k] * cps[k];
                    dp += d1[k] * cps[k];
                    ddp += d2[k] * cps[k];
                }
                const glm::dvec3 r = p - target[j];
                const double fp = glm::dot(dp, dp) + glm::dot(r, ddp);
                if (!(fp > 0.0))
                    break;
                u[j] = std::clamp(u[j] - glm::dot(r, dp) / fp, 0.0, static_cast<double>(m - 1));
            }
        Eigen::MatrixXd h = Eigen::MatrixXd::Zero(unknowns, unknowns);
        Eigen::VectorXd g = Eigen::VectorXd::Zero(unknowns);
        for (std::size_t j = 0; j < n; ++j)
        {
            basis_row(u[j], m, row.data(), d1.data());
            glm::dvec3 p(0.0), dp(0.0);
            for (std::size_t k = 0; k < m; ++k)
            {
                p += row[k] * cps[k];
                dp += d1[k] * cps[k];
            }
            const glm::dvec3 r = p - target[j];
            const double len = glm::length(dp);
            const glm::dvec3 t = len > 0.0 ? dp / len : glm::dvec3(0.0);
            // M = I - (1 - along) t t^T; the whole distance at the tip, whose parameter is fixed:
            // its foot cannot slide there, and the key strand's length hangs on it.
            const double free = j + 1 == n ? 0.0 : 1.0 - along;
            double mm[3][3];
            for (int x = 0; x < 3; ++x)
                for (int y = 0; y < 3; ++y)
                    mm[x][y] = (x == y ? 1.0 : 0.0) - free * t[x] * t[y];
            double mr[3];
            for (int x = 0; x < 3; ++x)
                mr[x] = mm[x][0] * r[0] + mm[x][1] * r[1] + mm[x][2] * r[2];
            for (std::size_t k = 1; k < m; ++k)
            {
                if (row[k] == 0.0)
                    continue;
                const auto bk = static_cast<Eigen::Index>(3 * (k - 1));
                for (int x = 0; x < 3; ++x)
                    g(bk + x) += row[k] * mr[x];
                for (std::size_t l = 1; l < m; ++l)
                {
                    if (row[l] == 0.0)
                        continue;
                    const auto bl = static_cast<Eigen::Index>(3 * (l - 1));
                    const double w = row[k] * row[l];
                    for (int x = 0; x < 3; ++x)
                        for (int y = 0; y < 3; ++y)
                            h(bk + x, bl + y) += w * mm[x][y];
                }
            }
        }
        const Eigen::VectorXd delta = h.ldlt().solve(-g);
        std::vector<glm::dvec3> next = cps;
        for (std::size_t k = 1; k < m; ++k)
            for (int c = 0; c < 3; ++c)
                next[k][c] += delta(static_cast<Eigen::Index>(3 * (k - 1)) + c);
        if (!finite(next))
            break;
        const double rms = rms_of(next);
        cps = next;
        if (!(rms < best_rms * (1.0 - 1e-4)))
        {
            if (rms < best_rms)
            {
                best_rms = rms;
                best = next;
            }
            break;
        }
        best_rms = rms;
        best = next;
    }
    if (best.empty())
    { // only non-finite solves: the straight chord
        best.resize(m);
        for (std::size_t k = 0; k < m; ++k)
            best[k] = target.front() + (static_cast<double>(k) / static_cast<double>(m - 1)) *
                                           (target.back() - target.front());
    }
    return best;
}

void check_curve(const std::vector<glm::dvec3>& curve)
{
    if (curve.size() < 2)
        throw InvalidInputException("key strand fit: the curve needs at least 2 points, got " +
                                    std::to_string(curve.size()));
    for (std::size_t i = 0; i < curve.size(); ++i)
        if (!std::isfinite(curve[i].x) || !std::isfinite(curve[i].y) || !std::isfinite(curve[i].z))
            throw InvalidInputException("key strand fit: curve point " + std::to_string(i) +
                                        " is not finite");
}

// ---------------------------------------------------------------------------------------------
// Clustering.

// Everything the clustering of one fit shares (read only while pieces are clustered).
struct ClusterInput
{
    const detail::TriangleGraph* graph{nullptr};
    std::size_t dim{0};               // 3 (root) + 3 (samples - 1) (weighted shape)
    std::vector<double> feature;      // per node with roots: mean root and weighted shape
    std::vector<std::uint32_t> count; // strands per node
    std::vector<double> edge_cost;    // per CSR edge
};

struct Clustering
{
    std::vector<std::uint32_t> seeds;
    std::vector<int> owner; // per node of the piece (graph indexed)
    double energy{kInf};
};

double squared_distance(const double* a, const double* b, std::size_t n)
{
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i)
    {
        const double d = a[i] - b[i];
        s += d * d;
    }
    return s;
}

// The clustering of one connected piece of the scalp into k regions (nodes: the piece's graph
// nodes, ascending; occupied: those with roots).
class PieceClustering
{
public:
    PieceClustering(const ClusterInput& in, const std::vector<std::uint32_t>& nodes,
                    const std::vector<std::uint32_t>& occupied, int k)
        : in_(in), nodes_(nodes), occupied_(occupied), k_(k)
    {
        const std::size_t n = in_.graph->size();
        dist_.assign(n, kInf);
        done_.assign(n, 0);
        is_seed_.assign(n, 0);
    }

    Clustering run(std::uint64_t seed)
    {
        Clustering c;
        c.owner.assign(in_.graph->size(), -1);
        c.seeds = seed_kmeanspp(seed);
        settle(c);
        // Swaps: where two neighbouring regions are alike and another is two clusters in one
        // (the local optimum k-means seeding leaves), merging the first two and splitting the
        // third lowers the energy. Tried with the three regions of most energy, the merge of
        // least cost (Ward's: the energy it adds) among the other regions' neighbours; a swap is
        // kept when the clustering settled from its seeds has less energy.
        for (int swap = 0; swap < max_swaps_ && k_ >= 3; ++swap)
        {
            bool improved = false;
            for (const std::vector<std::uint32_t>& seeds : swap_candidates(c))
            {
                Clustering trial;
                trial.owner.assign(in_.graph->size(), -1);
                trial.seeds = seeds;
                settle(trial);
                if (trial.energy < c.energy * (1.0 - 1e-12))
                {
                    c = std::move(trial);
                    improved = true;
                    break;
                }
            }
            if (!improved)
                break;
        }
        return c;
    }

private:
    static constexpr int max_swaps_ = 64;

    const double* x(std::uint32_t v) const { return in_.feature.data() + in_.dim * v; }

    // Lloyd iterations from the seeds (regions grown, each seed moved to its region's centre)
    // until the seeds stay, then Hartigan's moves on the borders; the energy.
    void settle(Clustering& c)
    {
        for (int it = 0; it < 40; ++it)
        {
            grow(c);
            const std::vector<std::uint32_t> next = recentred(c, centres_of(c));
            if (next == c.seeds)
                break;
            c.seeds = next;
            if (it == 39)
                grow(c);
        }
        refine(c);
        const std::vector<double> centres = centres_of(c);
        c.energy = 0.0;
        for (std::uint32_t v : occupied_)
            c.energy += in_.count[v] * squared_distance(x(v), centre(centres, c.owner[v]), in_.dim);
    }

    // The seeds of up to three swaps of `c` (see run), the most promising first.
    std::vector<std::vector<std::uint32_t>> swap_candidates(const Clustering& c)
    {
        const detail::TriangleGraph& g = *in_.graph;
        const std::size_t d = in_.dim;
        const auto k = static_cast<std::size_t>(k_);
        const std::vector<double> centres = centres_of(c);
        std::vector<double> weight(k, 0.0), energy(k, 0.0);
        for (std::uint32_t v : occupied_)
        {
            const auto s = static_cast<std::size_t>(c.owner[v]);
            weight[s] += in_.count[v];
            energy[s] += in_.count[v] * squared_distance(x(v), centre(centres, c.owner[v]), d);
        }
        // Neighbouring regions, each pair once, with Ward's cost of merging them.
        struct Pair
        {
            double cost;
            std::size_t a, b;
        };
        std::vector<Pair> pairs;
        for (std::uint32_t v : nodes_)
            for (std::uint32_t e = g.offset[v]; e < g.offset[v + 1]; ++e)
            {
                const auto a = static_cast<std::size_t>(c.owner[v]);
                const auto b = static_cast<std::size_t>(c.owner[g.neighbour[e]]);
                if (a < b)
                    pairs.push_back({weight[a] * weight[b] / (weight[a] + weight[b]) *
                                         squared_distance(centre(centres, static_cast<int>(a)),
                                                          centre(centres, static_cast<int>(b)), d),
                                     a, b});
            }
        std::sort(pairs.begin(), pairs.end(), [](const Pair& p, const Pair& q) {
            return p.cost != q.cost ? p.cost < q.cost : (p.a != q.a ? p.a < q.a : p.b < q.b);
        });
        pairs.erase(
            std::unique(pairs.begin(), pairs.end(),
                        [](const Pair& p, const Pair& q) { return p.a == q.a && p.b == q.b; }),
            pairs.end());
        std::vector<std::size_t> order(k);
        std::iota(order.begin(), order.end(), std::size_t{0});
        std::stable_sort(order.begin(), order.end(),
                         [&](std::size_t p, std::size_t q) { return energy[p] > energy[q]; });
        std::vector<std::vector<std::uint32_t>> out;
        for (std::size_t i = 0; i < order.size() && out.size() < 3; ++i)
        {
            const std::size_t split = order[i];
            const auto merge = std::find_if(pairs.begin(), pairs.end(), [&](const Pair& p) {
                return p.a != split && p.b != split;
            });
            if (merge == pairs.end())
                continue;
            // The split region's two new seeds: its triangle with roots farthest from its centre,
            // and the one farthest from that.
            std::uint32_t first = c.seeds[split], second = c.seeds[split];
            double far = -1.0;
            for (std::uint32_t v : occupied_)
                if (static_cast<std::size_t>(c.owner[v]) == split)
                {
                    const double d2 =
                        squared_distance(x(v), centre(centres, static_cast<int>(split)), d);
                    if (d2 > far)
                    {
                        far = d2;
                        first = v;
                    }
                }
            far = -1.0;
            for (std::uint32_t v : occupied_)
                if (static_cast<std::size_t>(c.owner[v]) == split)
                {
                    const double d2 = squared_distance(x(v), x(first), d);
                    if (d2 > far)
                    {
                        far = d2;
                        second = v;
                    }
                }
            if (first == second)
                continue;
            std::vector<std::uint32_t> seeds = c.seeds;
            seeds[split] = first;
            seeds[merge->b] = second;
            // The merged region's seed: its triangle with roots nearest their common centre.
            std::vector<double> joint(d);
            for (std::size_t t = 0; t < d; ++t)
                joint[t] = (weight[merge->a] * centre(centres, static_cast<int>(merge->a))[t] +
                            weight[merge->b] * centre(centres, static_cast<int>(merge->b))[t]) /
                           (weight[merge->a] + weight[merge->b]);
            double near = kInf;
            for (std::uint32_t v : occupied_)
            {
                const auto s = static_cast<std::size_t>(c.owner[v]);
                if (s != merge->a && s != merge->b)
                    continue;
                const double d2 = squared_distance(x(v), joint.data(), d);
                if (d2 < near)
                {
                    near = d2;
                    seeds[merge->a] = v;
                }
            }
            out.push_back(std::move(seeds));
        }
        return out;
    }
    const double* centre(const std::vector<double>& centres, int s) const
    {
        return centres.data() + in_.dim * static_cast<std::size_t>(s);
    }

    // Greedy k-means++ (strand-weighted) over the triangles with roots: each seed the best of
    // 2 + ln k candidates drawn in proportion to weight times squared distance to the seeds so far,
    // the one that lowers that potential most. A triangle drawn already has weight 0.
    std::vector<std::uint32_t> seed_kmeanspp(std::uint64_t seed)
    {
        Random rng(seed);
        const std::size_t n = occupied_.size();
        const int trials = 2 + static_cast<int>(std::log(static_cast<double>(k_)));
        std::vector<double> d2(n, kInf), candidate_d2(n), best_d2(n);
        std::vector<std::uint8_t> taken(n, 0);
        std::vector<std::uint32_t> seeds;
        const auto weight = [&](std::size_t i) {
            if (taken[i])
                return 0.0;
            const double w = in_.count[occupied_[i]];
            return seeds.empty() ? w : w * d2[i];
        };
        const auto draw = [&]() {
            double sum = 0.0;
            for (std::size_t i = 0; i < n; ++i)
                sum += weight(i);
            if (!(sum > 0.0))
            {
                for (std::size_t i = 0; i < n; ++i)
                    if (!taken[i])
                        return i;
                return std::size_t{0};
            }
            const double target = rng.uniform() * sum;
            double acc = 0.0;
            std::size_t last = 0;
            for (std::size_t i = 0; i < n; ++i)
            {
                const double w = weight(i);
                if (w <= 0.0)
                    continue;
                acc += w;
                last = i;
                if (acc > target)
                    return i;
            }
            return last;
        };
        while (static_cast<int>(seeds.size()) < k_)
        {
            std::size_t chosen = n;
            double chosen_potential = kInf;
            const int tries = seeds.empty() ? 1 : trials;
            for (int t = 0; t < tries; ++t)
            {
                const std::size_t cand = draw();
                const double* c = x(occupied_[cand]);
                tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256),
                                  [&](const tbb::blocked_range<std::size_t>& r) {
                                      for (std::size_t i = r.begin(); i != r.end(); ++i)
                                          candidate_d2[i] = std::min(
                                              d2[i], squared_distance(x(occupied_[i]), c, in_.dim));
                                  });
                double potential = 0.0;
                for (std::size_t i = 0; i < n; ++i)
                    potential += in_.count[occupied_[i]] * candidate_d2[i];
                if (chosen == n || potential < chosen_potential)
                {
                    chosen = cand;
                    chosen_potential = potential;
                    best_d2.swap(candidate_d2);
                }
            }
            d2.swap(best_d2);
            taken[chosen] = 1;
            seeds.push_back(occupied_[chosen]);
        }
        return seeds;
    }

    // Multi-source Dijkstra from the seeds over the piece: each node to the seed nearest by edge
    // cost; a seed is never taken by another, so no region is empty, and each region is a tree of
    // shortest paths, so it is connected.
    void grow(Clustering& c)
    {
        const detail::TriangleGraph& g = *in_.graph;
        for (std::uint32_t v : nodes_)
        {
            c.owner[v] = -1;
            dist_[v] = kInf;
            done_[v] = 0;
            is_seed_[v] = 0;
        }
        heap_.clear();
        for (int s = 0; s < k_; ++s)
        {
            const std::uint32_t v = c.seeds[static_cast<std::size_t>(s)];
            c.owner[v] = s;
            dist_[v] = 0.0;
            is_seed_[v] = 1;
            heap_.push(0.0, v);
        }
        while (!heap_.empty())
        {
            const detail::NodeHeap::Item top = heap_.pop();
            const std::uint32_t v = top.node;
            if (done_[v] || top.dist > dist_[v])
                continue;
            done_[v] = 1;
            for (std::uint32_t e = g.offset[v]; e < g.offset[v + 1]; ++e)
            {
                const std::uint32_t u = g.neighbour[e];
                if (is_seed_[u] || done_[u])
                    continue;
                const double nd = top.dist + in_.edge_cost[e];
                if (nd < dist_[u])
                {
                    dist_[u] = nd;
                    c.owner[u] = c.owner[v];
                    heap_.push(nd, u);
                }
            }
        }
    }

    // Each region's strand-weighted mean features.
    std::vector<double> centres_of(const Clustering& c) const
    {
        const std::size_t d = in_.dim;
        std::vector<double> sum(d * static_cast<std::size_t>(k_), 0.0);
        std::vector<double> weight(static_cast<std::size_t>(k_), 0.0);
        for (std::uint32_t v : occupied_)
        {
            const auto s = static_cast<std::size_t>(c.owner[v]);
            const double w = in_.count[v];
            weight[s] += w;
            for (std::size_t i = 0; i < d; ++i)
                sum[d * s + i] += w * x(v)[i];
        }
        for (std::size_t s = 0; s < weight.size(); ++s)
            for (std::size_t i = 0; i < d; ++i)
                sum[d * s + i] /= weight[s];
        return sum;
    }

    // Each seed moves to the triangle with roots of its region nearest the region's centre.
    std::vector<std::uint32_t> recentred(const Clustering& c, const std::vector<double>& centres)
    {
        std::vector<std::uint32_t> next = c.seeds;
        std::vector<double> best(static_cast<std::size_t>(k_), kInf);
        for (std::uint32_t v : occupied_)
        {
            const auto s = static_cast<std::size_t>(c.owner[v]);
            const double d2 = squared_distance(x(v), centre(centres, c.owner[v]), in_.dim);
            if (d2 < best[s])
            {
                best[s] = d2;
                next[s] = v;
            }
        }
        return next;
    }

    // Whether region `s` (`size` nodes) stays connected without node `t`.
    bool connected_without(const Clustering& c, int s, std::uint32_t t, std::size_t size)
    {
        return cut_.stays_connected_without(*in_.graph, c.owner, s, t, size);
    }

    // Hartigan's moves on the border: a triangle with roots goes to a neighbouring region when
    // that lowers the energy (its centres moving with it), its own region stays connected and it
    // is not a seed; until no move helps.
    void refine(Clustering& c)
    {
        const detail::TriangleGraph& g = *in_.graph;
        const std::size_t d = in_.dim;
        const auto k = static_cast<std::size_t>(k_);
        std::vector<double> sum(d * k, 0.0), weight(k, 0.0);
        std::vector<std::size_t> size(k, 0);
        for (std::uint32_t v : nodes_)
            ++size[static_cast<std::size_t>(c.owner[v])];
        for (std::uint32_t v : occupied_)
        {
            const auto s = static_cast<std::size_t>(c.owner[v]);
            weight[s] += in_.count[v];
            for (std::size_t i = 0; i < d; ++i)
                sum[d * s + i] += in_.count[v] * x(v)[i];
        }
        for (std::uint32_t v : nodes_)
            is_seed_[v] = 0;
        for (std::uint32_t v : c.seeds)
            is_seed_[v] = 1;
        std::vector<double> mean(d);
        const auto cost_to = [&](std::uint32_t v, std::size_t s) {
            for (std::size_t i = 0; i < d; ++i)
                mean[i] = sum[d * s + i] / weight[s];
            return squared_distance(x(v), mean.data(), d);
        };
        for (int pass = 0; pass < 100; ++pass)
        {
            bool moved = false;
            for (std::uint32_t v : occupied_)
            {
                if (is_seed_[v])
                    continue;
                const auto from = static_cast<std::size_t>(c.owner[v]);
                const double n = in_.count[v];
                if (!(weight[from] > n))
                    continue;
                const double leave = n * weight[from] / (weight[from] - n) * cost_to(v, from);
                std::size_t best = k;
                double best_gain = 1e-12 * leave;
                for (std::uint32_t e = g.offset[v]; e < g.offset[v + 1]; ++e)
                {
                    const auto to = static_cast<std::size_t>(c.owner[g.neighbour[e]]);
                    if (to == from || c.owner[g.neighbour[e]] < 0)
                        continue;
                    const double gain = leave - n * weight[to] / (weight[to] + n) * cost_to(v, to);
                    if (gain > best_gain)
                    {
                        best_gain = gain;
                        best = to;
                    }
                }
                if (best == k || !connected_without(c, static_cast<int>(from), v, size[from]))
                    continue;
                c.owner[v] = static_cast<int>(best);
                --size[from];
                ++size[best];
                weight[from] -= n;
                weight[best] += n;
                for (std::size_t i = 0; i < d; ++i)
                {
                    sum[d * from + i] -= n * x(v)[i];
                    sum[d * best + i] += n * x(v)[i];
                }
                moved = true;
            }
            if (!moved)
                break;
        }
    }

    const ClusterInput& in_;
    const std::vector<std::uint32_t>& nodes_;
    const std::vector<std::uint32_t>& occupied_;
    int k_;
    std::vector<double> dist_;
    std::vector<std::uint8_t> done_;
    std::vector<std::uint8_t> is_seed_;
    detail::RegionCut cut_;
    detail::NodeHeap heap_;
};

// One wisp as the clustering made it: its nodes with roots, the nodes without that join them, and
// its strands (indices into the used strands, ascending).
struct WispCluster
{
    std::vector<std::uint32_t> occupied;
    std::vector<std::uint32_t> connecting;
    std::vector<std::uint32_t> strands;
};

// The regions of `c` over `nodes` as wisps (appended to `out`): each region's triangles with
// roots, joined through the region by the paths from its seed that enter the fewest triangles
// without roots (Dijkstra, such a triangle costing more than any path through the piece).
void add_wisps(const ClusterInput& in, const std::vector<std::uint32_t>& nodes,
               const std::vector<std::uint32_t>& occupied, const Clustering& c,
               std::vector<WispCluster>& out)
{
    const detail::TriangleGraph& g = *in.graph;
    const std::size_t first = out.size();
    out.resize(first + c.seeds.size());
    for (std::uint32_t v : occupied)
        out[first + static_cast<std::size_t>(c.owner[v])].occupied.push_back(v);
    if (occupied.size() == nodes.size())
        return;
    double longest = 0.0;
    for (std::uint32_t v : nodes)
        for (std::uint32_t e = g.offset[v]; e < g.offset[v + 1]; ++e)
            longest += in.edge_cost[e];
    const double penalty = 2.0 * longest + 1.0;
    std::vector<double> dist(g.size(), kInf);
    std::vector<std::uint32_t> parent(g.size(), 0);
    std::vector<std::uint8_t> done(g.size(), 0);
    detail::NodeHeap heap;
    for (std::uint32_t s : c.seeds)
    {
        dist[s] = 0.0;
        parent[s] = s;
        heap.push(0.0, s);
    }
    while (!heap.empty())
    {
        const detail::NodeHeap::Item top = heap.pop();
        const std::uint32_t v = top.node;
        if (done[v] || top.dist > dist[v])
            continue;
        done[v] = 1;
        for (std::uint32_t e = g.offset[v]; e < g.offset[v + 1]; ++e)
        {
            const std::uint32_t u = g.neighbour[e];
            if (done[u] || c.owner[u] != c.owner[v])
                continue;
            const double nd = top.dist + in.edge_cost[e] + (in.count[u] == 0 ? penalty : 0.0);
            if (nd < dist[u])
            {
                dist[u] = nd;
                parent[u] = v;
                heap.push(nd, u);
            }
        }
    }
    std::vector<std::uint8_t> in_wisp(g.size(), 0);
    for (std::uint32_t v : occupied)
        in_wisp[v] = 1;
    for (std::uint32_t v : occupied)
        for (std::uint32_t x = parent[v]; !in_wisp[x]; x = parent[x])
        {
            in_wisp[x] = 1;
            out[first + static_cast<std::size_t>(c.owner[x])].connecting.push_back(x);
        }
    for (std::size_t w = first; w < out.size(); ++w)
        std::sort(out[w].connecting.begin(), out[w].connecting.end());
}

// ---------------------------------------------------------------------------------------------
// One wisp's fit.

struct UsedStrands
{
    HairStrands hair;                // the used strands, translated where snapped
    std::vector<double> length;      // head units
    ResampledStrands resampled;      // at options.samples fractions
    std::vector<std::uint32_t> node; // graph node of the root's triangle
};

// What every wisp's fit reads.
struct FitContext
{
    const Head* head{nullptr};
    const FitOptions* options{nullptr};
    const RootAttachment* roots{nullptr};
    const UsedStrands* used{nullptr};
    const ClusterInput* clusters{nullptr};
    double shape_scale{1.0}; // shape_weight / sqrt(samples - 1)
    DistributionParams params;

    // A used strand's features: its root, then its samples after the root relative to it, scaled.
    void feature(std::size_t i, double* out) const
    {
        const double* q = used->resampled.strand(i);
        for (int c = 0; c < 3; ++c)
            out[c] = q[c];
        for (std::size_t k = 3; k < clusters->dim; ++k)
            out[k] = shape_scale * (q[k] - q[k % 3]);
    }
};

struct WispResult
{
    Wisp wisp;
    WispFit fit;
    double energy{0.0}; // sum over its strands, head units squared
};

// The members' mean at the arc lengths `arcs`, each relative to its own root, and how many reach
// each (a member reaches arc lengths up to its own length).
void member_mean(const UsedStrands& u, const std::vector<std::uint32_t>& members,
                 const std::vector<double>& arcs, std::vector<glm::dvec3>& mean,
                 std::vector<std::size_t>& reached)
{
    const std::size_t n = arcs.size();
    mean.assign(n, glm::dvec3(0.0));
    reached.assign(n, 0);
    std::vector<glm::dvec3> at(n);
    for (std::uint32_t i : members)
    {
        const std::size_t got = points_at_arcs(u.hair.strand_points(i), u.hair.strand_size(i),
                                               u.length[i], arcs.data(), n, at.data());
        for (std::size_t j = 0; j < got; ++j)
        {
            mean[j] += at[j];
            ++reached[j];
        }
    }
    for (std::size_t j = 0; j < n; ++j)
        if (reached[j] > 0)
            mean[j] /= static_cast<double>(reached[j]);
}

WispResult fit_wisp(const FitContext& ctx, const WispCluster& cl, std::size_t index)
{
    const UsedStrands& u = *ctx.used;
    const ClusterInput& in = *ctx.clusters;
    const FitOptions& options = *ctx.options;
    const Head& head = *ctx.head;
    const detail::TriangleGraph& graph = *in.graph;
    const std::size_t dim = in.dim;
    const double cm = head.units().cm_per_unit;

    WispResult out;
    Wisp& wisp = out.wisp;
    WispFit& fit = out.fit;
    wisp.id = static_cast<std::uint32_t>(index + 1);
    wisp.name = "fit " + std::to_string(wisp.id);
    wisp.colour = detail::numbered_wisp_colour(index);
    wisp.params = ctx.params;
    wisp.params.shape_variation = 0.0;
    wisp.params.shape = ShapeOperators{};
    wisp.params.parameterization = Parameterization::Uniform;
    wisp.params.root_sampling = RootSampling::Uniform;
    wisp.seed = 0;
    const std::vector<std::uint32_t>& members = cl.strands;
    const std::size_t n = members.size();
    fit.wisp_id = wisp.id;
    fit.members = static_cast<std::uint32_t>(n);

    // The wisp's centre in features (its energy), and its medoid: under squared distances the
    // member nearest the mean, of the shape alone here (the key strand is rooted apart).
    std::vector<double> centre(dim, 0.0), x(dim);
    for (std::uint32_t i : members)
    {
        ctx.feature(i, x.data());
        for (std::size_t k = 0; k < dim; ++k)
            centre[k] += x[k];
    }
    for (std::size_t k = 0; k < dim; ++k)
        centre[k] /= static_cast<double>(n);
    const glm::dvec3 mean_root(centre[0], centre[1], centre[2]);
    std::uint32_t medoid = members.front();
    double medoid_d2 = kInf;
    for (std::uint32_t i : members)
    {
        ctx.feature(i, x.data());
        out.energy += squared_distance(x.data(), centre.data(), dim);
        const double d2 = squared_distance(x.data() + 3, centre.data() + 3, dim - 3);
        if (d2 < medoid_d2)
        {
            medoid_d2 = d2;
            medoid = i;
        }
    }

    // Lengths.
    std::vector<double> lengths(n);
    double mean_length = 0.0;
    for (std::size_t j = 0; j < n; ++j)
    {
        lengths[j] = u.length[members[j]];
        mean_length += lengths[j];
    }
    mean_length /= static_cast<double>(n);
    const LengthModel lm = fit_length_model(lengths);
    const double key_length = lm.key_length;

    // The members' mean at key_samples arc lengths up to K; near the tip only the longest
    // members reach, and samples that fewer than a tenth of them reach (at least one) are not
    // used: the central strand goes on straight there.
    const auto key_samples = static_cast<std::size_t>(options.key_samples);
    std::vector<double> arcs(key_samples);
    for (std::size_t j = 0; j < key_samples; ++j)
        arcs[j] = key_length * static_cast<double>(j) / static_cast<double>(key_samples - 1);
    std::vector<glm::dvec3> mean;
    std::vector<std::size_t> reached;
    member_mean(u, members, arcs, mean, reached);
    const std::size_t enough = std::max<std::size_t>(1, (n + 9) / 10);
    std::size_t mean_reliable = 0;
    while (mean_reliable < key_samples && reached[mean_reliable] >= enough)
        ++mean_reliable;

    std::vector<glm::dvec3> central;
    std::size_t reliable = 0;
    if (options.key == KeyEstimate::Mean)
    {
        central = mean;
        reliable = mean_reliable;
    }
    else
    {
        fit.medoid = ctx.roots->used[medoid];
        central.assign(key_samples, glm::dvec3(0.0));
        reliable = points_at_arcs(u.hair.strand_points(medoid), u.hair.strand_size(medoid),
                                  u.length[medoid], arcs.data(), key_samples, central.data());
        // The medoid's own tip when it is shorter than K, so that its end is kept.
        const float* p = u.hair.strand_points(medoid);
        const glm::dvec3 tip = point_of(p, u.hair.strand_size(medoid) - 1) - point_of(p, 0);
        if (reliable < key_samples && glm::length(tip - central[reliable - 1]) > 0.0)
            central[reliable++] = tip;
    }
    central[0] = glm::dvec3(0.0);
    if (reliable < key_samples)
    {
        std::vector<glm::dvec3> part(
            central.begin(),
            central.begin() + static_cast<std::ptrdiff_t>(std::max<std::size_t>(reliable, 1)));
        if (last_direction(part) == glm::dvec3(0.0))
        {
            // Not even the first sample: along the members' mean root-to-tip direction.
            glm::dvec3 sum(0.0);
            for (std::uint32_t i : members)
            {
                const float* p = u.hair.strand_points(i);
                sum += point_of(p, u.hair.strand_size(i) - 1) - point_of(p, 0);
            }
            const double len = glm::length(sum);
            part = {glm::dvec3(0.0), key_length * (len > 0.0 ? sum / len : glm::dvec3(0, 1, 0))};
        }
        central = resample_uniform(with_length(part, key_length), key_samples);
    }

    // The first triangle: the one with roots nearest the members' mean root (Mean), or the
    // medoid's (Medoid); then the others ascending.
    std::uint32_t first = cl.occupied.front();
    if (options.key == KeyEstimate::Medoid)
        first = u.node[medoid];
    else
    {
        double nearest = kInf;
        for (std::uint32_t v : cl.occupied)
        {
            const double* f = in.feature.data() + dim * v;
            const glm::dvec3 d = glm::dvec3(f[0], f[1], f[2]) - mean_root;
            if (glm::dot(d, d) < nearest)
            {
                nearest = glm::dot(d, d);
                first = v;
            }
        }
    }
    wisp.triangles.push_back(graph.triangle[first]);
    for (const std::vector<std::uint32_t>* list : {&cl.occupied, &cl.connecting})
        for (std::uint32_t v : *list)
            if (v != first)
                wisp.triangles.push_back(graph.triangle[v]);
    std::sort(wisp.triangles.begin() + 1, wisp.triangles.end());
    double area = 0.0;
    for (std::uint32_t t : wisp.triangles)
        area += head.triangle_areas()[t];

    // The key strand, rooted at the first triangle's centroid as the editor roots key strands.
    const KeyStrandFit key =
        fit_key_strand(central, to_head_units(options.key_tolerance_cm, head.units()),
                       options.max_key_control_points, wisp.params.samples_per_segment, key_length);
    const glm::dvec3 root = triangle_centroid(head.mesh(), wisp.triangles[0]);
    for (const glm::dvec3& p : key.control_points)
        wisp.control_points.push_back(ControlPoint{root + p, {1.0, 0.0, 0.0, 0.0}});
    wisp.control_points[0].position = root;

    // Offsets: the members' spread across their mean at the mean's samples (whichever strand
    // the key strand follows: it is the spread the generator draws about a key strand), each at
    // the key strand parameter of its arc length. With n_j members at sample j the mean square
    // about their own mean is (n_j - 1) / n_j of the one about the true centre: corrected.
    const SampledCurve k = sampled_key(key.control_points, wisp.params.samples_per_segment);
    std::vector<double> parameter, square, weight;
    std::vector<glm::dvec3> tangent(mean_reliable, glm::dvec3(0.0));
    for (std::size_t j = 1; j < mean_reliable; ++j)
    {
        const glm::dvec3 d = mean[std::min(j + 1, mean_reliable - 1)] - mean[j - 1];
        const double len = glm::length(d);
        tangent[j] = len > 0.0 ? d / len : glm::dvec3(0.0);
    }
    std::vector<double> sq(mean_reliable, 0.0);
    std::vector<glm::dvec3> at(key_samples);
    for (std::uint32_t i : members)
    {
        const std::size_t got = points_at_arcs(u.hair.strand_points(i), u.hair.strand_size(i),
                                               u.length[i], arcs.data(), mean_reliable, at.data());
        for (std::size_t j = 1; j < got; ++j)
        {
            glm::dvec3 d = at[j] - mean[j];
            d -= glm::dot(d, tangent[j]) * tangent[j];
            sq[j] += glm::dot(d, d);
        }
    }
    double sq_total = 0.0, weight_total = 0.0;
    std::size_t ki = 0;
    for (std::size_t j = 1; j < mean_reliable; ++j)
    {
        if (reached[j] < 2)
            continue;
        const double m = static_cast<double>(reached[j]);
        // The key strand's parameter at this arc length (its samples' table).
        while (ki + 2 < k.arc_length.size() && k.arc_length[ki + 1] < arcs[j])
            ++ki;
        const double c = k.arc_length[ki + 1] - k.arc_length[ki];
        const double f = c > 0.0 ? std::clamp((arcs[j] - k.arc_length[ki]) / c, 0.0, 1.0) : 0.0;
        parameter.push_back(k.parameter[ki] + f * (k.parameter[ki + 1] - k.parameter[ki]));
        square.push_back(sq[j] / (m - 1.0));
        weight.push_back(m);
        sq_total += sq[j];
        weight_total += m - 1.0;
    }
    const OffsetModel om = fit_offset_model(parameter, square, weight);

    const double area_cm2 = area * cm * cm;
    const double density = static_cast<double>(n) / area_cm2;
    wisp.params.density = std::min(density, kMaxDensity);
    wisp.params.length_sd = lm.length_sd;
    wisp.params.max_offset = std::min(om.max_offset * cm, max_coordinate);
    wisp.params.offset_growth = std::min(om.offset_growth * cm, max_coordinate);

    fit.triangles = static_cast<std::uint32_t>(wisp.triangles.size());
    fit.connecting_triangles = static_cast<std::uint32_t>(cl.connecting.size());
    fit.area_cm2 = area_cm2;
    fit.density = density;
    fit.key_length_cm = key_length * cm;
    fit.mean_length_cm = mean_length * cm;
    fit.length_ratio_sd = lm.ratio_sd;
    fit.lengths_outside = lm.outside;
    fit.length_sd = lm.length_sd;
    fit.max_offset_cm = wisp.params.max_offset;
    fit.offset_growth_cm = wisp.params.offset_growth;
    fit.lateral_rms_cm = weight_total > 0.0 ? std::sqrt(sq_total / weight_total) * cm : 0.0;
    fit.control_points = static_cast<int>(wisp.control_points.size());
    fit.key_rms_cm = key.rms * cm;
    return out;
}

} // namespace

// ---------------------------------------------------------------------------------------------

const char* to_string(KeyEstimate key)
{
    return key == KeyEstimate::Medoid ? "medoid" : "mean";
}

KeyEstimate parse_key_estimate(const std::string& text)
{
    if (text == "mean")
        return KeyEstimate::Mean;
    if (text == "medoid")
        return KeyEstimate::Medoid;
    throw InvalidInputException("key: \"" + text + "\" is not one of mean, medoid");
}

void validate_fit_options(const FitOptions& o)
{
    const auto fail = [](const std::string& what) { throw InvalidInputException("fit: " + what); };
    if (o.wisps < 1)
        fail("the number of wisps must be at least 1, got " + std::to_string(o.wisps));
    if (!std::isfinite(o.root_tolerance_cm) || o.root_tolerance_cm < 0.0)
        fail("the root tolerance must be a finite number of cm >= 0, got " +
             format_number(o.root_tolerance_cm));
    if (o.key != KeyEstimate::Mean && o.key != KeyEstimate::Medoid)
        fail("the key strand estimate must be mean or medoid");
    if (!std::isfinite(o.key_tolerance_cm) || o.key_tolerance_cm < 0.0)
        fail("the key strand tolerance must be a finite number of cm >= 0, got " +
             format_number(o.key_tolerance_cm));
    if (o.samples < min_compare_samples || o.samples > max_compare_samples)
        fail("the clustering samples must be in [" + std::to_string(min_compare_samples) + ", " +
             std::to_string(max_compare_samples) + "], got " + std::to_string(o.samples));
    if (o.key_samples < 8 || o.key_samples > 1024)
        fail("the key strand samples must be in [8, 1024], got " + std::to_string(o.key_samples));
    if (o.max_key_control_points < 2 || o.max_key_control_points > o.key_samples / 2)
        fail("the most key strand control points must be in [2, key samples / 2 = " +
             std::to_string(o.key_samples / 2) + "], got " +
             std::to_string(o.max_key_control_points));
    if (!std::isfinite(o.shape_weight) || o.shape_weight <= 0.0 || o.shape_weight > 1000.0)
        fail("the shape weight must be in (0, 1000], got " + format_number(o.shape_weight));
    if (o.restarts < 1 || o.restarts > 1000)
        fail("the restarts must be in [1, 1000], got " + std::to_string(o.restarts));
    if (o.threads < 0)
        fail("the thread count must be >= 0 (0 = all), got " + std::to_string(o.threads));
}

RootAttachment attach_roots(const HairStrands& reference, const Head& head, double tolerance_cm,
                            bool snap)
{
    if (!std::isfinite(tolerance_cm) || tolerance_cm < 0.0)
        throw InvalidInputException("fit: the root tolerance must be a finite number of cm >= 0, "
                                    "got " +
                                    format_number(tolerance_cm));
    check_strand_offsets(reference);
    const std::size_t n = reference.strand_count();
    if (n > std::numeric_limits<std::uint32_t>::max())
        throw InvalidInputException("fit: more than 2^32 - 1 reference strands");
    enum Kind : std::uint8_t
    {
        Short,
        ZeroLength,
        Usable
    };
    std::vector<std::uint8_t> kind(n, Short);
    std::vector<std::uint32_t> bad_point(n, std::numeric_limits<std::uint32_t>::max());
    std::vector<SurfacePoint> closest(n);
    std::vector<double> distance(n, 0.0);
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, n, 64), [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t s = r.begin(); s != r.end(); ++s)
            {
                const float* p = reference.strand_points(s);
                const std::uint32_t m = reference.strand_size(s);
                for (std::uint32_t j = 0; j < 3 * m; ++j)
                    if (!std::isfinite(p[j]))
                    {
                        bad_point[s] = j / 3;
                        break;
                    }
                if (bad_point[s] != std::numeric_limits<std::uint32_t>::max() || m < 2)
                    continue;
                if (!(polyline_length(p, m) > 0.0))
                {
                    kind[s] = ZeroLength;
                    continue;
                }
                kind[s] = Usable;
                const glm::dvec3 root = point_of(p, 0);
                closest[s] = head.closest_scalp_point(root);
                distance[s] = glm::length(closest[s].position - root);
            }
        });
    RootAttachment a;
    a.tolerance_cm = tolerance_cm;
    a.snapped = snap;
    const double cm = head.units().cm_per_unit;
    for (std::size_t s = 0; s < n; ++s)
    {
        const auto index = static_cast<std::uint32_t>(s);
        if (bad_point[s] != std::numeric_limits<std::uint32_t>::max())
            throw InvalidInputException("fit: reference strand " + std::to_string(s) + " point " +
                                        std::to_string(bad_point[s]) + " is not finite");
        if (kind[s] == Short)
        {
            a.short_strands.push_back(index);
            continue;
        }
        if (kind[s] == ZeroLength)
        {
            a.zero_length.push_back(index);
            continue;
        }
        const double d_cm = distance[s] * cm;
        a.max_root_distance_cm = std::max(a.max_root_distance_cm, d_cm);
        glm::dvec3 shift(0.0);
        if (d_cm > tolerance_cm)
        {
            a.off_scalp.push_back(index);
            if (!snap)
                continue;
            shift = closest[s].position - point_of(reference.strand_points(s), 0);
        }
        a.used.push_back(index);
        a.triangle.push_back(closest[s].triangle);
        a.translation.push_back(shift);
    }
    return a;
}

KeyStrandFit fit_key_strand(const std::vector<glm::dvec3>& curve, double tolerance,
                            int control_point_limit, int samples_per_segment, double length)
{
    check_curve(curve);
    if (!std::isfinite(tolerance) || tolerance < 0.0)
        throw InvalidInputException("key strand fit: the tolerance must be finite and >= 0, got " +
                                    format_number(tolerance));
    if (control_point_limit < 2 || control_point_limit > static_cast<int>(max_control_points))
        throw InvalidInputException("key strand fit: the most control points must be in [2, " +
                                    std::to_string(max_control_points) + "], got " +
                                    std::to_string(control_point_limit));
    if (samples_per_segment < 1 || samples_per_segment > 64)
        throw InvalidInputException("key strand fit: samples per segment must be in [1, 64], got " +
                                    std::to_string(samples_per_segment));
    if (!std::isfinite(length) || length < 0.0)
        throw InvalidInputException("key strand fit: the length must be finite and >= 0, got " +
                                    format_number(length));
    const double curve_length = cumulative_lengths(curve).back();
    if (!(curve_length > 0.0))
        throw InvalidInputException("key strand fit: the curve has length 0");

    // Enough points that no fit is underdetermined: a coarse curve is its own chords.
    const std::size_t n = std::max<std::size_t>(
        {curve.size(), 2 * static_cast<std::size_t>(control_point_limit), 16});
    // The curve the key strand is to follow: cut or continued straight to `length`.
    std::vector<glm::dvec3> target = resample_uniform(curve, n);
    if (length > 0.0)
        target = resample_uniform(with_length(target, length), n);
    const double target_length = cumulative_lengths(target).back();

    // m control points fitted to `work`, measured against `target`.
    const auto fit_with = [&](const std::vector<glm::dvec3>& work, std::size_t m) {
        KeyStrandFit fit;
        fit.control_points = solve_control_points(work, m, samples_per_segment);
        const SampledCurve key = sampled_key(fit.control_points, samples_per_segment);
        fit.rms = rms_between(resample_uniform(key.positions, n), target);
        fit.length = key.arc_length.back();
        return fit;
    };
    // The length asked for: the curve's tip extended or cut, to the length found by the secant
    // method on (key strand length - length), the first step in proportion.
    const auto with_asked_length = [&](KeyStrandFit fit, std::size_t m) {
        double w0 = target_length, f0 = fit.length - length;
        double w1 = target_length * (length / fit.length);
        for (int round = 0; round < 6 && std::abs(fit.length - length) > 1e-9 * length; ++round)
        {
            if (!(w1 > 0.0) || !std::isfinite(w1))
                break;
            KeyStrandFit next = fit_with(resample_uniform(with_length(target, w1), n), m);
            const double f1 = next.length - length;
            if (std::abs(f1) < std::abs(fit.length - length))
                fit = std::move(next);
            if (!(f1 != f0))
                break;
            const double w2 = w1 - f1 * (w1 - w0) / (f1 - f0);
            w0 = w1;
            f0 = f1;
            w1 = w2;
        }
        return fit;
    };

    // The fewest control points within the tolerance, their length then corrected (which moves
    // the fit by about the length's change, far less than a tolerance): if that takes it beyond
    // the tolerance, the search goes on.
    KeyStrandFit best;
    best.rms = kInf;
    std::size_t best_m = 0;
    for (std::size_t m = 2; m <= static_cast<std::size_t>(control_point_limit); ++m)
    {
        KeyStrandFit fit = fit_with(target, m);
        if (fit.rms <= tolerance && length > 0.0)
            fit = with_asked_length(std::move(fit), m);

        if (fit.rms <= tolerance)
        {
            fit.control_points[0] = curve[0];
            return fit;
        }
        if (fit.rms < best.rms)
        {
            best = std::move(fit);
            best_m = m;
        }
    }
    if (length > 0.0)
        best = with_asked_length(std::move(best), best_m);
    best.control_points[0] = curve[0];
    return best;
}

double length_ratio_sd(double length_sd)
{
    if (!(length_sd > 0.0))
        return 0.0;
    const double a = kLengthHalfWidth / length_sd;
    const double phi = std::exp(-0.5 * a * a) / std::sqrt(2.0 * 3.14159265358979323846);
    const double mass = std::erf(a / std::sqrt(2.0));
    const double factor = 1.0 - 2.0 * a * phi / mass;
    return length_sd * std::sqrt(std::max(factor, 0.0));
}

LengthModel fit_length_model(const std::vector<double>& lengths)
{
    if (lengths.empty())
        throw InvalidInputException("length model: no lengths");
    double sum = 0.0;
    for (std::size_t i = 0; i < lengths.size(); ++i)
    {
        if (!std::isfinite(lengths[i]) || !(lengths[i] > 0.0))
            throw InvalidInputException("length model: length " + std::to_string(i) + " is " +
                                        format_number(lengths[i]) + "; must be finite and > 0");
        sum += lengths[i];
    }
    const auto n = static_cast<double>(lengths.size());
    LengthModel m;
    m.key_length = sum / n / kLengthMean;
    double mean_ratio = 0.0;
    for (double l : lengths)
        mean_ratio += l / m.key_length;
    mean_ratio /= n;
    double ss = 0.0;
    for (double l : lengths)
    {
        const double r = l / m.key_length;
        ss += (r - mean_ratio) * (r - mean_ratio);
        if (r < kLengthMean - kLengthHalfWidth - 1e-9 || r > kLengthMean + kLengthHalfWidth + 1e-9)
            ++m.outside;
    }
    m.ratio_sd = lengths.size() > 1 ? std::sqrt(ss / (n - 1.0)) : 0.0;
    if (!(m.ratio_sd > 0.0))
        return m;
    if (m.ratio_sd >= length_ratio_sd(1.0))
    {
        m.length_sd = 1.0;
        return m;
    }
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 200 && hi - lo > 1e-15; ++i)
    {
        const double mid = 0.5 * (lo + hi);
        (length_ratio_sd(mid) < m.ratio_sd ? lo : hi) = mid;
    }
    m.length_sd = 0.5 * (lo + hi);
    return m;
}

OffsetModel fit_offset_model(const std::vector<double>& parameter,
                             const std::vector<double>& mean_square,
                             const std::vector<double>& weight)
{
    if (parameter.size() != mean_square.size() || parameter.size() != weight.size())
        throw InvalidInputException("offset model: " + std::to_string(parameter.size()) +
                                    " parameters, " + std::to_string(mean_square.size()) +
                                    " mean squares and " + std::to_string(weight.size()) +
                                    " weights");
    struct Row
    {
        double c, e, h, s, w;
    };
    std::vector<Row> rows;
    bool growth = false;
    for (std::size_t i = 0; i < parameter.size(); ++i)
    {
        const double u = parameter[i], s = mean_square[i], w = weight[i];
        if (!std::isfinite(u) || !std::isfinite(s) || !std::isfinite(w) || u < 0.0 || w < 0.0)
            throw InvalidInputException("offset model: entry " + std::to_string(i) +
                                        " is not finite, or has a negative parameter or weight");
        if (w == 0.0)
            continue;
        // m(u) = 2/3 (c R^2 + e R g + h g^2).
        Row r{0.0, 0.0, 0.0, s, w};
        if (u < 1.0)
            r.c = 0.6 * u * u;
        else
        {
            const double t = u - 1.0;
            r.c = 0.6;
            r.e = 1.5 * t;
            r.h = t * t;
            growth = growth || t > 0.0;
        }
        rows.push_back(r);
    }
    OffsetModel out;
    if (rows.empty())
        return out;
    constexpr double k = 2.0 / 3.0;
    // The linear fit of (R^2, R g, g^2), then R and g from its ends.
    const Eigen::Index cols = growth ? 3 : 1;
    Eigen::MatrixXd a(static_cast<Eigen::Index>(rows.size()), cols);
    Eigen::VectorXd b(static_cast<Eigen::Index>(rows.size()));
    double max_s = 0.0;
    for (std::size_t i = 0; i < rows.size(); ++i)
    {
        const auto r = static_cast<Eigen::Index>(i);
        const double sw = std::sqrt(rows[i].w);
        a(r, 0) = sw * k * rows[i].c;
        if (growth)
        {
            a(r, 1) = sw * k * rows[i].e;
            a(r, 2) = sw * k * rows[i].h;
        }
        b(r) = sw * rows[i].s;
        max_s = std::max(max_s, rows[i].s);
    }
    if (!(max_s > 0.0))
        return out;
    const Eigen::VectorXd x = a.colPivHouseholderQr().solve(b);
    double big_r = std::sqrt(std::max(x(0), 0.0));
    double g = growth ? std::sqrt(std::max(x(2), 0.0)) : 0.0;
    if (!(big_r > 0.0) && !(g > 0.0))
        big_r = std::sqrt(max_s); // anything but the stationary point at 0
    const auto objective = [&](double rr, double gg) {
        double f = 0.0;
        for (const Row& row : rows)
        {
            const double d = k * (row.c * rr * rr + row.e * rr * gg + row.h * gg * gg) - row.s;
            f += row.w * d * d;
        }
        return f;
    };
    // Projected Gauss-Newton with step halving, so that every step lowers the objective.
    double f = objective(big_r, g);
    for (int it = 0; it < 100; ++it)
    {
        double jtj[3] = {0.0, 0.0, 0.0}, jtr[2] = {0.0, 0.0};
        for (const Row& row : rows)
        {
            const double d =
                k * (row.c * big_r * big_r + row.e * big_r * g + row.h * g * g) - row.s;
            const double jr = k * (2.0 * row.c * big_r + row.e * g);
            const double jg = growth ? k * (row.e * big_r + 2.0 * row.h * g) : 0.0;
            jtj[0] += row.w * jr * jr;
            jtj[1] += row.w * jr * jg;
            jtj[2] += row.w * jg * jg;
            jtr[0] += row.w * jr * d;
            jtr[1] += row.w * jg * d;
        }
        // A little damping keeps the 2x2 system solvable where a column vanishes.
        const double damp = 1e-12 * (jtj[0] + jtj[2]) + 1e-300;
        const double a00 = jtj[0] + damp, a01 = jtj[1], a11 = jtj[2] + damp;
        const double det = a00 * a11 - a01 * a01;
        if (!(det > 0.0))
            break;
        double dr = -(a11 * jtr[0] - a01 * jtr[1]) / det;
        double dg = growth ? -(a00 * jtr[1] - a01 * jtr[0]) / det : 0.0;
        bool improved = false;
        for (int half = 0; half < 40; ++half)
        {
            const double nr = std::max(big_r + dr, 0.0), ng = std::max(g + dg, 0.0);
            const double nf = objective(nr, ng);
            if (nf < f)
            {
                const double moved = std::abs(nr - big_r) + std::abs(ng - g);
                big_r = nr;
                g = ng;
                f = nf;
                improved = moved > 1e-15 * (big_r + g);
                break;
            }
            dr *= 0.5;
            dg *= 0.5;
        }
        if (!improved)
            break;
    }
    out.max_offset = big_r;
    out.offset_growth = g;
    return out;
}

namespace {

// FitOptions::progress over fit_style's steps, from any thread: a step of `span` of the whole
// made of `units` equal parts, each told as it ends (in whatever order the threads end them).
class FitProgress
{
public:
    explicit FitProgress(const std::function<bool(double)>& report)
        : report_(report ? &report : nullptr)
    {}

    void at(double fraction)
    {
        if (!report_)
            return;
        std::lock_guard<std::mutex> lock(mutex_);
        tell_(fraction);
    }
    void start_step(double begin, double span, std::size_t units)
    {
        std::lock_guard<std::mutex> lock(mutex_);
        begin_ = begin;
        span_ = span;
        units_ = std::max<std::size_t>(units, 1);
        done_ = 0;
        if (report_)
            tell_(begin);
    }
    void unit_done()
    {
        if (!report_)
            return;
        std::lock_guard<std::mutex> lock(mutex_);
        ++done_;
        tell_(begin_ + span_ * static_cast<double>(done_) / static_cast<double>(units_));
    }

private:
    void tell_(double fraction)
    {
        if (cancelled_)
            throw FitCancelled();
        last_ = std::max(last_, std::clamp(fraction, 0.0, 1.0));
        if (!(*report_)(last_))
        {
            cancelled_ = true;
            throw FitCancelled();
        }
    }

    const std::function<bool(double)>* report_;
    std::mutex mutex_;
    double last_{0.0};
    double begin_{0.0};
    double span_{0.0};
    std::size_t units_{1};
    std::size_t done_{0};
    bool cancelled_{false};
};

} // namespace

StyleFit fit_style(const HairStrands& reference, const Head& head, const FitOptions& options)
{
    validate_fit_options(options);
    StyleFit result;
    FitProgress progress(options.progress);
    progress.at(0.0);
    run_in_arena(options.threads, [&] {
        FitReport& report = result.report;
        report.reference_strands = reference.strand_count();
        report.roots = attach_roots(reference, head, options.root_tolerance_cm, options.snap_roots);
        progress.at(0.15);
        const RootAttachment& roots = report.roots;
        const std::size_t used = roots.used.size();
        if (used == 0)
            throw InvalidInputException(
                "fit: no usable reference strand (" + std::to_string(reference.strand_count()) +
                " strands: " + std::to_string(roots.short_strands.size()) +
                " of fewer than 2 points, " + std::to_string(roots.zero_length.size()) +
                " of length 0, " + std::to_string(roots.off_scalp.size()) +
                " with the root off the scalp by more than " +
                format_number(options.root_tolerance_cm) + " cm)");
        if (static_cast<std::size_t>(options.wisps) > used)
            throw InvalidInputException("fit: " + std::to_string(options.wisps) + " wisps from " +
                                        std::to_string(used) +
                                        " usable reference strands; a wisp needs a strand");

        // The used strands, snapped ones moved onto the scalp.
        UsedStrands u;
        std::vector<std::uint32_t> offsets(used + 1, 0);
        for (std::size_t i = 0; i < used; ++i)
            offsets[i + 1] = offsets[i] + reference.strand_size(roots.used[i]);
        u.hair.strand_offsets = offsets;
        u.hair.points.resize(3 * std::size_t{offsets.back()});
        u.length.resize(used);
        tbb::parallel_for(std::size_t{0}, used, [&](std::size_t i) {
            const float* p = reference.strand_points(roots.used[i]);
            const std::uint32_t m = reference.strand_size(roots.used[i]);
            float* q = u.hair.points.data() + 3 * std::size_t{offsets[i]};
            const glm::dvec3& t = roots.translation[i];
            for (std::uint32_t j = 0; j < 3 * m; ++j)
                q[j] = t == glm::dvec3(0.0) ? p[j] : static_cast<float>(double{p[j]} + t[j % 3]);
            u.length[i] = polyline_length(q, m);
        });
        u.hair.lengths.assign(u.length.begin(), u.length.end());
        u.resampled = resample_strands(u.hair, options.samples, "reference");

        const std::vector<std::uint32_t>& scalp = head.scalp_triangles();
        const detail::TriangleGraph graph = detail::build_triangle_graph(head, scalp);
        u.node.resize(used);
        for (std::size_t i = 0; i < used; ++i)
            u.node[i] = static_cast<std::uint32_t>(
                std::lower_bound(scalp.begin(), scalp.end(), roots.triangle[i]) - scalp.begin());

        FitContext ctx;
        ctx.head = &head;
        ctx.options = &options;
        ctx.roots = &roots;
        ctx.used = &u;
        ClusterInput in;
        ctx.clusters = &in;
        const auto samples = static_cast<std::size_t>(options.samples);
        ctx.shape_scale = options.shape_weight / std::sqrt(static_cast<double>(samples - 1));
        in.graph = &graph;
        in.dim = 3 * samples;
        const std::size_t dim = in.dim;

        // Triangle features: the mean root and weighted shape of the strands on each node.
        in.feature.assign(dim * graph.size(), 0.0);
        in.count.assign(graph.size(), 0);
        std::vector<double> x(dim);
        for (std::size_t i = 0; i < used; ++i)
        {
            ctx.feature(i, x.data());
            double* f = in.feature.data() + dim * u.node[i];
            for (std::size_t k = 0; k < dim; ++k)
                f[k] += x[k];
            ++in.count[u.node[i]];
        }
        std::vector<std::uint32_t> occupied;
        for (std::uint32_t v = 0; v < graph.size(); ++v)
            if (in.count[v] > 0)
            {
                occupied.push_back(v);
                for (std::size_t k = 0; k < dim; ++k)
                    in.feature[dim * v + k] /= in.count[v];
            }
        if (static_cast<std::size_t>(options.wisps) > occupied.size())
            throw InvalidInputException(
                "fit: " + std::to_string(options.wisps) + " wisps, but the roots of the " +
                std::to_string(used) + " usable reference strands lie on " +
                std::to_string(occupied.size()) +
                " scalp triangles; a wisp needs a triangle with roots of its own");

        // Nodes without roots take the shape of the nearest node with roots (Dijkstra over
        // centroid distances), so that every edge has a shape difference.
        std::vector<std::uint32_t> shape_of(graph.size(), 0);
        {
            std::vector<double> dist(graph.size(), kInf);
            std::vector<std::uint8_t> done(graph.size(), 0);
            detail::NodeHeap heap;
            for (std::uint32_t v : occupied)
            {
                dist[v] = 0.0;
                shape_of[v] = v;
                heap.push(0.0, v);
            }
            while (!heap.empty())
            {
                const detail::NodeHeap::Item top = heap.pop();
                if (done[top.node] || top.dist > dist[top.node])
                    continue;
                done[top.node] = 1;
                for (std::uint32_t e = graph.offset[top.node]; e < graph.offset[top.node + 1]; ++e)
                {
                    const std::uint32_t w = graph.neighbour[e];
                    const double nd = top.dist + graph.weight[e];
                    if (!done[w] && nd < dist[w])
                    {
                        dist[w] = nd;
                        shape_of[w] = shape_of[top.node];
                        heap.push(nd, w);
                    }
                }
            }
        }
        in.edge_cost.resize(graph.neighbour.size());
        tbb::parallel_for(std::size_t{0}, graph.size(), [&](std::size_t v) {
            const double* a = in.feature.data() + dim * shape_of[v] + 3;
            for (std::uint32_t e = graph.offset[v]; e < graph.offset[v + 1]; ++e)
            {
                const double* b = in.feature.data() + dim * shape_of[graph.neighbour[e]] + 3;
                const double l = graph.weight[e];
                in.edge_cost[e] = std::sqrt(l * l + squared_distance(a, b, dim - 3));
            }
        });

        // Pieces of the scalp with roots, and their share of the wisps.
        int piece_count = 0;
        const std::vector<int> piece = detail::graph_components(graph, piece_count);
        std::vector<std::vector<std::uint32_t>> piece_nodes(static_cast<std::size_t>(piece_count));
        std::vector<std::vector<std::uint32_t>> piece_occupied(piece_nodes.size());
        for (std::uint32_t v = 0; v < graph.size(); ++v)
        {
            piece_nodes[static_cast<std::size_t>(piece[v])].push_back(v);
            if (in.count[v] > 0)
                piece_occupied[static_cast<std::size_t>(piece[v])].push_back(v);
        }
        std::vector<std::size_t> with_roots; // pieces with roots, in piece order
        std::vector<double> piece_strands;
        std::vector<std::size_t> piece_size;
        for (std::size_t c = 0; c < piece_nodes.size(); ++c)
            if (!piece_occupied[c].empty())
            {
                with_roots.push_back(c);
                double strands = 0.0;
                for (std::uint32_t v : piece_occupied[c])
                    strands += in.count[v];
                piece_strands.push_back(strands);
                piece_size.push_back(piece_occupied[c].size());
            }
        const std::vector<int> share =
            detail::allocate_wisps(piece_strands, piece_size, options.wisps);

        // Every (piece, restart) clustered independently from its own seed; per piece the least
        // energy wins (the earliest restart of equal energy).
        const auto restarts = static_cast<std::size_t>(options.restarts);
        std::vector<Clustering> runs(with_roots.size() * restarts);
        progress.start_step(0.2, 0.55, runs.size());
        tbb::parallel_for(std::size_t{0}, runs.size(), [&](std::size_t job) {
            const std::size_t p = job / restarts, r = job % restarts;
            if (share[p] == 0)
            {
                progress.unit_done();
                return;
            }
            const std::size_t c = with_roots[p];
            PieceClustering clustering(in, piece_nodes[c], piece_occupied[c], share[p]);
            std::uint64_t seed = mix64(options.seed);
            seed = mix64(seed ^ (c + 1));
            seed = mix64(seed ^ (r + 1));
            runs[job] = clustering.run(seed);
            progress.unit_done();
        });
        std::vector<WispCluster> clusters;
        for (std::size_t p = 0; p < with_roots.size(); ++p)
        {
            const std::size_t c = with_roots[p];
            if (share[p] == 0)
            {
                for (std::size_t i = 0; i < used; ++i)
                    if (piece[u.node[i]] == static_cast<int>(c))
                        report.unreached.push_back(roots.used[i]);
                continue;
            }
            const Clustering* best = &runs[p * restarts];
            for (std::size_t r = 1; r < restarts; ++r)
                if (runs[p * restarts + r].energy < best->energy)
                    best = &runs[p * restarts + r];
            add_wisps(in, piece_nodes[c], piece_occupied[c], *best, clusters);
        }
        std::sort(report.unreached.begin(), report.unreached.end());
        std::vector<int> cluster_of(graph.size(), -1);
        for (std::size_t w = 0; w < clusters.size(); ++w)
            for (std::uint32_t v : clusters[w].occupied)
                cluster_of[v] = static_cast<int>(w);
        for (std::size_t i = 0; i < used; ++i)
            if (cluster_of[u.node[i]] >= 0)
                clusters[static_cast<std::size_t>(cluster_of[u.node[i]])].strands.push_back(
                    static_cast<std::uint32_t>(i));
        // Document order: by each wisp's first strand, so that it does not depend on labels.
        std::sort(clusters.begin(), clusters.end(), [](const WispCluster& a, const WispCluster& b) {
            return a.strands.front() < b.strands.front();
        });

        // Each wisp's key strand and parameters, independently.
        const StyleDocument base = edit::new_document(head, options.name);
        ctx.params = base.defaults.params;
        std::vector<WispResult> results(clusters.size());
        progress.start_step(0.75, 0.25, clusters.size());
        tbb::parallel_for(std::size_t{0}, clusters.size(), [&](std::size_t w) {
            results[w] = fit_wisp(ctx, clusters[w], w);
            progress.unit_done();
        });

        StyleDocument& doc = result.document;
        doc = base;
        doc.seed = options.seed;
        doc.wisps.reserve(results.size());
        double energy = 0.0;
        for (WispResult& r : results)
        {
            doc.wisps.push_back(std::move(r.wisp));
            const WispFit& f = r.fit;
            report.wisps.push_back(f);
            report.fitted_strands += f.members;
            energy += r.energy;
            report.key_rms_mean_cm += f.key_rms_cm;
            report.key_rms_max_cm = std::max(report.key_rms_max_cm, f.key_rms_cm);
            if (f.key_rms_cm > options.key_tolerance_cm)
                ++report.keys_over_tolerance;
            if (f.density > kMaxDensity)
                ++report.densities_clamped;
        }
        report.key_rms_mean_cm /= static_cast<double>(report.wisps.size());
        const double cm = head.units().cm_per_unit;
        report.energy_cm2 = energy / static_cast<double>(report.fitted_strands) * cm * cm;
        validate_against_head(doc, head);
        for (const Wisp& w : doc.wisps)
            validate_params(w.params, wisp_label(w));
    });
    progress.at(1.0);
    return result;
}

} // namespace hair
