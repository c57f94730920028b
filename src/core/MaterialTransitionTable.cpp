#include "core/MaterialTransitionTable.h"

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace mvr {

namespace {

void requireColor(const Rgba& c, int from, int to) {
    for (float v : {c.r, c.g, c.b, c.a})
        if (!(std::isfinite(v) && v >= 0.f && v <= 1.f))
            throw std::invalid_argument("material transition (" + std::to_string(from) + " -> " + std::to_string(to) +
                                        "): colour channels must be finite and in [0, 1], got " + std::to_string(v));
}

} // namespace

MaterialTransitionTable::MaterialTransitionTable(int materials) {
    if (materials < 0 || materials > kMaxMaterials)
        throw std::invalid_argument("material transition table: material count must be in [0, " +
                                    std::to_string(kMaxMaterials) + "], got " + std::to_string(materials));
    materials_ = materials;
    cells_.assign(std::size_t(order()) * std::size_t(order()), kDefaultCell);
}

const Rgba& MaterialTransitionTable::at(int from, int to) const {
    const int n = order();
    if (from < 0 || from >= n || to < 0 || to >= n)
        throw std::out_of_range("material transition (" + std::to_string(from) + " -> " + std::to_string(to) +
                                ") outside the " + std::to_string(n) + "x" + std::to_string(n) + " table");
    return cells_[std::size_t(from) * std::size_t(n) + std::size_t(to)];
}

void MaterialTransitionTable::set(int from, int to, const Rgba& c) {
    (void)at(from, to); // bounds check first: an index error is the more basic one
    requireColor(c, from, to);
    cells_[std::size_t(from) * std::size_t(order()) + std::size_t(to)] = c;
}

void MaterialTransitionTable::addMaterial() {
    if (materials_ >= kMaxMaterials)
        throw std::length_error("material transition table: at most " + std::to_string(kMaxMaterials) +
                                " materials (8-bit material ids)");
    const std::size_t n = std::size_t(order());
    const std::size_t m = n + 1;
    std::vector<Rgba> cells(m * m, kDefaultCell);
    for (std::size_t from = 0; from < n; ++from)
        for (std::size_t to = 0; to < n; ++to) cells[from * m + to] = cells_[from * n + to];
    cells_ = std::move(cells);
    ++materials_;
}

void MaterialTransitionTable::removeMaterial(int id) {
    if (id < 1 || id > materials_)
        throw std::out_of_range("material transition table: no material " + std::to_string(id) + " to remove (have 1.." +
                                std::to_string(materials_) + ")");
    // Copy every cell whose row and column both survive; skipping index `id` on both axes is
    // what shifts later materials down by one (the reference dropped the last row instead).
    const std::size_t n = std::size_t(order());
    const std::size_t m = n - 1;
    const std::size_t gone = std::size_t(id);
    std::vector<Rgba> cells(m * m);
    for (std::size_t from = 0, f = 0; from < n; ++from) {
        if (from == gone) continue;
        for (std::size_t to = 0, t = 0; to < n; ++to) {
            if (to == gone) continue;
            cells[f * m + t] = cells_[from * n + to];
            ++t;
        }
        ++f;
    }
    cells_ = std::move(cells);
    --materials_;
}

} // namespace mvr
