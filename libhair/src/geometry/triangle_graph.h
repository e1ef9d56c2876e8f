#pragma once
// Internal to libhair's .cpp files: the graph of a set of scalp triangles over their shared
// edges, and what the scalp's partitions share on it (the fill's wisps, style_fit's clusters):
// connected pieces, a fixed-order heap for multi-source Dijkstra, wisps shared out among pieces,
// and the colours of numbered wisps.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

#include "hair/head/head.h"

namespace hair::detail {

//! The triangle graph of a set of scalp triangles (local indices 0..n-1, in the order given).
struct TriangleGraph
{
    std::vector<std::uint32_t> triangle; //!< local -> mesh triangle
    std::vector<double> area;            //!< head units squared
    std::vector<glm::dvec3> centroid;
    std::vector<std::uint32_t> offset; //!< CSR adjacency: node v's edges [offset[v], offset[v+1])
    std::vector<std::uint32_t> neighbour;
    std::vector<double> weight; //!< centroid distance, never 0 (1e-12 added)

    std::size_t size() const { return triangle.size(); }
};

//! Two triangles are neighbours when they share an edge (two vertex indices); neighbours are
//! listed in ascending order.
TriangleGraph build_triangle_graph(const Head& head, const std::vector<std::uint32_t>& triangles);

//! Connected components over shared edges, numbered in order of their smallest local index;
//! `count` receives their number.
std::vector<int> graph_components(const TriangleGraph& g, int& count);

//! A binary min-heap on (distance, node), ties to the smaller node, so that a multi-source
//! Dijkstra settles nodes in an order fixed by its input alone.
class NodeHeap
{
public:
    struct Item
    {
        double dist;
        std::uint32_t node;
    };

    bool empty() const { return items_.empty(); }
    void clear() { items_.clear(); }
    void push(double dist, std::uint32_t node);
    Item pop();

private:
    static bool before(const Item& a, const Item& b)
    {
        return a.dist < b.dist || (a.dist == b.dist && a.node < b.node);
    }
    std::vector<Item> items_;
};

//! Whether a region of the graph stays connected when one of its nodes leaves it: the test that
//! keeps a partition's regions contiguous while triangles move between them (the fill's
//! balancing, style_fit's border moves). Keeps its scratch between calls.
class RegionCut
{
public:
    //! Whether region `s` of `owner` (`region_size` nodes, `t` among them) stays connected
    //! without `t`: false for a region of one node, or when `t` has no neighbour in it.
    bool stays_connected_without(const TriangleGraph& g, const std::vector<int>& owner, int s,
                                 std::uint32_t t, std::size_t region_size);

private:
    std::vector<std::uint32_t> mark_;
    std::uint32_t stamp_{0};
    std::vector<std::uint32_t> stack_;
};

//! `count` wisps shared out among pieces of weight `weight` (area, strands): at least one each,
//! heaviest pieces first, while there are wisps; the rest one at a time to the piece with the
//! largest weight per wisp; never more than a piece's `size` (its triangles).
std::vector<int> allocate_wisps(const std::vector<double>& weight,
                                const std::vector<std::size_t>& size, int count);

//! The colour of the `i`-th new wisp: golden-ratio hues (neighbours in order differ), muted so
//! that hair reads as hair.
std::array<float, 3> numbered_wisp_colour(std::size_t i);

} // namespace hair::detail
