#include "core/SettingsSchema.h"

#include "core/Error.h"
#include "core/StrictJson.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace mvr {

namespace {

using json = nlohmann::json;

// Accessors of one member: `acc` returns a reference to it inside a RenderSettings.
template <typename Acc>
void bindMember(SettingSpec& s, Acc acc) {
    using T = std::remove_cvref_t<decltype(acc(std::declval<RenderSettings&>()))>;
    s.get = [acc](const RenderSettings& r) { return SettingValue(acc(const_cast<RenderSettings&>(r))); };
    s.set = [acc](RenderSettings& r, const SettingValue& v) { acc(r) = std::get<T>(v); };
}

// An enum member shown by name.
template <typename E, typename Acc>
void bindChoice(SettingSpec& s, Acc acc, std::string_view (*name)(E), std::optional<E> (*parse)(std::string_view),
                std::function<std::vector<std::string>()> choices) {
    s.get = [acc, name](const RenderSettings& r) {
        return SettingValue(std::string(name(acc(const_cast<RenderSettings&>(r)))));
    };
    s.set = [acc, parse](RenderSettings& r, const SettingValue& v) { acc(r) = *parse(std::get<std::string>(v)); };
    s.choices = std::move(choices);
}

template <std::size_t N, typename E>
std::function<std::vector<std::string>()> enumChoices(std::string_view (*name)(E)) {
    return [name] {
        std::vector<std::string> out;
        for (std::size_t i = 0; i < N; ++i) out.emplace_back(name(E(i)));
        return out;
    };
}

struct Row {
    std::string_view key;
    SettingType type;
    double min, max;
    std::string_view unit, label, group, tooltip;
    double uiStep = 0.0;
};

SettingSpec make(const Row& r) {
    SettingSpec s;
    s.key = r.key;
    s.type = r.type;
    s.min = r.min;
    s.max = r.max;
    s.unit = r.unit;
    s.label = r.label;
    s.group = r.group;
    s.tooltip = r.tooltip;
    s.uiStep = r.uiStep;
    return s;
}

#define MVR_MEMBER(m) [](RenderSettings & settings_) -> auto& { return settings_.m; }

constexpr std::string_view kRender = "Rendering", kView = "View", kClip = "Clip box", kMaterial = "Materials", kMip = "MIP",
                           kFull = "Full-data search";
constexpr double kBig = 1 << 20;

bool graphBackend(const RenderSettings& s) {
    return s.fullData.backend == AnnBackend::Hnsw || s.fullData.backend == AnnBackend::FaissHnsw;
}

std::vector<SettingSpec> buildSchema() {
    using T = SettingType;
    std::vector<SettingSpec> v;
    // Refinements of the last added spec.
    auto when = [&](bool (*f)(const RenderSettings&)) { v.back().actsWhen = f; };
    auto zeroShows = [&](std::string_view t) { v.back().zeroText = t; };
    auto add = [&](const Row& r, auto acc) {
        SettingSpec s = make(r);
        bindMember(s, acc);
        v.push_back(std::move(s));
    };
    {
        SettingSpec s = make({"mode", T::Choice, 0, 0, "", "Render mode", kRender,
                              "How samples are classified and composited (the mode table)."});
        bindChoice<RenderMode>(s, MVR_MEMBER(mode), &renderModeName, &parseRenderMode, [] {
            std::vector<std::string> out;
            for (const ModeInfo& m : modeTable()) out.emplace_back(m.name);
            return out;
        });
        v.push_back(std::move(s));
    }
    add({"step_size", T::Double, 0.01, 5.0, "voxels", "Step size", kRender,
         "Distance between samples along a ray; smaller is finer and slower.", 0.05},
        MVR_MEMBER(stepSize));
    add({"ert_threshold", T::Double, 0.01, 1.0, "", "ERT threshold", kRender,
         "Early ray termination at this accumulated opacity.", 0.01},
        MVR_MEMBER(ertThreshold));
    add({"empty_space_skipping", T::Bool, 0, 0, "", "Empty-space skipping", kRender,
         "Skip bricks the TF leaves transparent (never changes the image)."},
        MVR_MEMBER(emptySpaceSkipping));
    add({"background", T::Rgba, 0.0, 1.0, "", "Background", kRender, "Colour behind the volume (straight RGBA)."},
        MVR_MEMBER(background));
    add({"show_axes", T::Bool, 0, 0, "", "Orientation axes", kView,
         "Draw an x/y/z triad (red, green, blue) in the lower-left corner that turns with the camera."},
        MVR_MEMBER(showAxes));
    add({"show_bbox", T::Bool, 0, 0, "", "Bounding box", kView,
         "Draw the volume's box as lines on top of the image (not hidden by the volume)."},
        MVR_MEMBER(showBbox));
    add({"clip_min", T::Vec3, 0.0, 1.0, "", "Clip box minimum", kClip,
         "Lower corner of the clip box, normalised per axis (≤ clip_max).", 0.05},
        MVR_MEMBER(clipMin));
    add({"clip_max", T::Vec3, 0.0, 1.0, "", "Clip box maximum", kClip,
         "Upper corner of the clip box, normalised per axis (≥ clip_min).", 0.05},
        MVR_MEMBER(clipMax));
    add({"shading", T::Bool, 0, 0, "", "Surface shading", kMaterial, "Phong shading of material surfaces."},
        MVR_MEMBER(shading));
    add({"clutter_removal", T::Bool, 0, 0, "", "Clutter removal", kMaterial,
         "Ignore isolated voxels whose material differs from their neighbours'."},
        MVR_MEMBER(clutterRemoval));
    add({"surfacenets_smoothing", T::Int, 0, 64, "", "SurfaceNets smoothing", kMaterial,
         "Smoothing iterations of the SurfaceNets vertices (each stays inside its cube); 0 = edge-crossing means."},
        MVR_MEMBER(surfaceNetsSmoothing));
    zeroShows("off");
    {
        SettingSpec s = make({"mip_dimension", T::Int, 0, kBig, "", "MIP dimension", kMip,
                              "The data dimension the mip mode shows; [0, D)."});
        s.belowDims = true;
        bindMember(s, MVR_MEMBER(mipDimension));
        v.push_back(std::move(s));
    }
    {
        SettingSpec s = make({"full_data.backend", T::Choice, 0, 0, "", "Backend", kFull,
                              "Neighbour search: hnsw (graph), faiss-ivf, faiss-hnsw, faiss-flat (exact), flann, "
                              "kdtree (exact, low D), exact (brute force)."});
        bindChoice<AnnBackend>(s, MVR_MEMBER(fullData.backend), &annBackendName, &parseAnnBackend,
                               enumChoices<7, AnnBackend>(&annBackendName));
        v.push_back(std::move(s));
    }
    add({"full_data.k", T::Int, 1, 256, "", "Neighbours k", kFull, "Neighbours averaged per sample."},
        MVR_MEMBER(fullData.k));
    add({"full_data.M", T::Int, 2, 128, "", "HNSW M", kFull, "Links per node of the hnsw graph."},
        MVR_MEMBER(fullData.M));
    when(&graphBackend);
    add({"full_data.ef_construction", T::Int, 1, 4096, "", "HNSW efConstruction", kFull,
         "Candidate list while building the hnsw graph."},
        MVR_MEMBER(fullData.efConstruction));
    when(&graphBackend);
    add({"full_data.ef", T::Int, 1, 4096, "", "HNSW ef", kFull, "Candidate list per search."},
        MVR_MEMBER(fullData.ef));
    when(&graphBackend);
    add({"full_data.refine_spread", T::Double, 0.0, 1.0, "", "Refine spread", kFull,
         "Search again (with refine_ef) when the neighbours' positions spread more than this (normalised "
         "units); hnsw and faiss-hnsw, k ≥ 2; 0 = off.",
         0.01},
        MVR_MEMBER(fullData.refineSpread));
    when(&graphBackend);
    zeroShows("off");
    add({"full_data.refine_ef", T::Int, 1, 4096, "", "Refine ef", kFull,
         "ef of the second search (only when larger than ef)."},
        MVR_MEMBER(fullData.refineEf));
    when(&graphBackend);
    add({"full_data.nlist", T::Int, 1, kBig, "", "IVF lists", kFull, "faiss-ivf: number of inverted lists."},
        MVR_MEMBER(fullData.nlist));
    when([](const RenderSettings& r) { return r.fullData.backend == AnnBackend::FaissIvf; });
    add({"full_data.nprobe", T::Int, 1, kBig, "", "IVF probes", kFull, "faiss-ivf: lists visited per search."},
        MVR_MEMBER(fullData.nprobe));
    when([](const RenderSettings& r) { return r.fullData.backend == AnnBackend::FaissIvf; });
    add({"full_data.flann_trees", T::Int, 1, 64, "", "FLANN trees", kFull, "flann: randomised k-d trees."},
        MVR_MEMBER(fullData.flannTrees));
    when([](const RenderSettings& r) { return r.fullData.backend == AnnBackend::Flann; });
    add({"full_data.flann_checks", T::Int, 1, kBig, "", "FLANN checks", kFull, "flann: leaves checked per search."},
        MVR_MEMBER(fullData.flannChecks));
    when([](const RenderSettings& r) { return r.fullData.backend == AnnBackend::Flann; });
    {
        SettingSpec s = make({"full_data.aggregation", T::Choice, 0, 0, "", "Aggregation", kFull,
                              "How the neighbours' embedding positions combine into the sample's."});
        bindChoice<Aggregation>(s, MVR_MEMBER(fullData.aggregation), &aggregationName, &parseAggregation,
                                enumChoices<3, Aggregation>(&aggregationName));
        v.push_back(std::move(s));
    }
    add({"full_data.mst_filter", T::Bool, 0, 0, "", "MST outlier filter", kFull,
         "Drop neighbours far from the others in the embedding (minimum spanning tree)."},
        MVR_MEMBER(fullData.mstFilter));
    add({"full_data.mst_slack", T::Double, 0.0, 1.0, "", "MST slack", kFull,
         "Tolerance of the MST filter (normalised embedding units).", 0.005},
        MVR_MEMBER(fullData.mstSlack));
    when([](const RenderSettings& r) { return r.fullData.mstFilter; });
    add({"full_data.index_cache", T::Path, 0, 0, "", "Index cache", kFull,
         "Folder of cached indexes, relative to the scene file; empty = the user's cache directory."},
        MVR_MEMBER(fullData.indexCache));
    zeroShows("user cache directory");
    add({"full_data.memory_budget_mb", T::Int, 1, kBig, "MB", "Memory budget", kFull,
         "Memory for one batch of samples; a smaller budget means more, smaller batches."},
        MVR_MEMBER(fullData.memoryBudgetMB));
    add({"full_data.threads", T::Int, 0, 1024, "", "Threads", kFull,
         "Search threads (0 = all cores); hnsw graphs build serially (reproducible) unless this is 2 or more."},
        MVR_MEMBER(fullData.threads));
    zeroShows("all cores");
    add({"full_data.skip_masked", T::Bool, 0, 0, "", "Skip masked samples", kFull,
         "Samples in masked voxels are air and are not searched."},
        MVR_MEMBER(fullData.skipMasked));
    add({"full_data.wave_ert", T::Bool, 0, 0, "", "Wave ERT", kFull,
         "Resolve samples front to back and stop rays that became opaque."},
        MVR_MEMBER(fullData.waveErt));
    add({"full_data.retire_factor", T::Double, 0.0, 1.0, "", "Retire factor", kFull,
         "With wave ERT: a ray stops being resolved once its prefix lets through at most this fraction of "
         "1 − ert_threshold.",
         0.05},
        MVR_MEMBER(fullData.retireFactor));
    when([](const RenderSettings& r) { return r.fullData.waveErt; });
    add({"full_data.skip_tight_cells", T::Bool, 0, 0, "", "Skip tight cells", kFull,
         "Cells whose corners agree in data and embedding interpolate the corners' positions instead of searching."},
        MVR_MEMBER(fullData.skipTightCells));
    add({"full_data.tight_cell_data_eps", T::Double, 0.0, 1e6, "", "Tight cell: data", kFull,
         "Data spread of a tight cell, relative to the data's RMS spread.", 0.01},
        MVR_MEMBER(fullData.tightCellDataEps));
    when([](const RenderSettings& r) { return r.fullData.skipTightCells; });
    add({"full_data.tight_cell_embedding_eps", T::Double, 0.0, 1.0, "", "Tight cell: embedding", kFull,
         "Embedding spread of a tight cell (normalised units).", 0.01},
        MVR_MEMBER(fullData.tightCellEmbeddingEps));
    when([](const RenderSettings& r) { return r.fullData.skipTightCells; });
    add({"full_data.seed_from_corner", T::Bool, 0, 0, "", "Seed from corner", kFull,
         "Start each search from the neighbours of the cell's nearest corner voxel."},
        MVR_MEMBER(fullData.seedFromCorner));
    {
        SettingSpec s = make({"full_data.field_factor", T::Int, 2, 4, "", "Position field", kFull,
                              "Precompute a position field at this many times the volume resolution; 0 = off."});
        s.zeroMeansOff = true;
        s.zeroText = "off";
        bindMember(s, MVR_MEMBER(fullData.fieldFactor));
        v.push_back(std::move(s));
    }
    add({"full_data.exact_max_points", T::Int, 0, 1 << 24, "", "Exact up to", kFull,
         "Volumes with at most this many unmasked voxels are searched exactly (faiss Flat); 0 = never."},
        MVR_MEMBER(fullData.exactMaxPoints));
    zeroShows("never");
    add({"full_data.mixture_search", T::Bool, 0, 0, "", "Shared cell search", kFull,
         "Exact searches of one cell's samples share the dot products of its corners (same neighbours, less work)."},
        MVR_MEMBER(fullData.mixtureSearch));
    add({"full_data.library_search", T::Bool, 0, 0, "", "hnswlib's own search", kFull,
         "hnsw: search with hnswlib's searchKnn as the reference plugin does (same neighbours, slower)."},
        MVR_MEMBER(fullData.librarySearch));
    when([](const RenderSettings& r) { return r.fullData.backend == AnnBackend::Hnsw; });
    {
        SettingSpec s = make({"full_data.index_subsample", T::Choice, 0, 0, "", "Index subsample", kFull,
                              "Index only a representative subset of the unique voxels: off, random, kmeans "
                              "(k-means medoids) or auto (a subset only for large volumes)."});
        bindChoice<IndexSubsample>(s, MVR_MEMBER(fullData.indexSubsample), &indexSubsampleName, &parseIndexSubsample,
                                   enumChoices<4, IndexSubsample>(&indexSubsampleName));
        v.push_back(std::move(s));
    }
    add({"full_data.index_subsample_fraction", T::Double, 1e-6, 1.0, "", "Subsample fraction", kFull,
         "Share of the unique voxels the subsampled index keeps (random, kmeans, and auto where it subsamples).", 0.05},
        MVR_MEMBER(fullData.indexSubsampleFraction));
    when([](const RenderSettings& r) { return r.fullData.indexSubsample != IndexSubsample::Off; });
    return v;
}

#undef MVR_MEMBER

std::string number(double x) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.10g", x);
    return buf;
}

std::string vecText(const double* c, int n) {
    std::string out = "[";
    for (int i = 0; i < n; ++i) out += (i ? ", " : "") + number(c[i]);
    return out + "]";
}

std::string_view trim(std::string_view s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
    return s;
}

bool parseDouble(std::string_view t, double& out) {
    t = trim(t);
    if (t.empty()) return false;
    const std::string str(t);
    char* end = nullptr;
    out = std::strtod(str.c_str(), &end);
    return end == str.c_str() + str.size();
}

bool parseComponents(std::string_view t, double* out, int n) {
    t = trim(t);
    if (!t.empty() && t.front() == '[' && t.back() == ']') t = t.substr(1, t.size() - 2);
    for (int i = 0; i < n; ++i) {
        const std::size_t comma = t.find(',');
        if ((comma == std::string_view::npos) != (i == n - 1)) return false;
        if (!parseDouble(t.substr(0, comma), out[i])) return false;
        if (comma != std::string_view::npos) t.remove_prefix(comma + 1);
    }
    return true;
}

std::string found(const SettingSpec& s, const SettingValue& v) { return formatSettingValue(s, v); }

} // namespace

std::string_view settingTypeName(SettingType t) {
    switch (t) {
    case SettingType::Bool: return "bool";
    case SettingType::Int: return "int";
    case SettingType::Double: return "number";
    case SettingType::Choice: return "choice";
    case SettingType::Vec3: return "[x, y, z]";
    case SettingType::Rgba: return "[r, g, b, a]";
    case SettingType::Path: return "path";
    }
    return "?";
}

std::span<const SettingSpec> settingsSchema() {
    static const std::vector<SettingSpec> schema = buildSchema();
    return schema;
}

const SettingSpec* findSetting(std::string_view key) {
    for (const SettingSpec& s : settingsSchema())
        if (s.key == key) return &s;
    return nullptr;
}

std::vector<std::string_view> settingGroups() {
    std::vector<std::string_view> out;
    for (const SettingSpec& s : settingsSchema())
        if (std::find(out.begin(), out.end(), s.group) == out.end()) out.push_back(s.group);
    return out;
}

std::string SettingSpec::rangeText() const {
    switch (type) {
    case SettingType::Bool: return "true | false";
    case SettingType::Choice: {
        std::string out;
        for (const std::string& c : choices()) out += (out.empty() ? "" : " | ") + c;
        return out;
    }
    case SettingType::Path: return "a folder";
    default: break;
    }
    std::string hi = belowDims ? "D" : number(max);
    std::string r = "[" + number(min) + ", " + hi + (belowDims ? ")" : "]");
    if (zeroMeansOff) r = "0 (off) or " + r;
    if (type == SettingType::Vec3 || type == SettingType::Rgba) r = "each in " + r;
    if (!unit.empty()) r += " " + std::string(unit);
    return r;
}

bool SettingSpec::acts(const RenderSettings& s) const {
    return modeInfo(s.mode).reads(key) && (!actsWhen || actsWhen(s));
}

SettingValue SettingSpec::defaultValue() const { return get(RenderSettings{}); }

std::vector<std::string_view> SettingSpec::modes() const {
    std::vector<std::string_view> out;
    if (isCommonSetting(key)) return out;
    for (const ModeInfo& m : modeTable())
        if (m.reads(key)) out.push_back(m.name);
    return out;
}

std::string formatSettingValue(const SettingSpec& s, const SettingValue& v) {
    (void)s;
    if (auto* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
    if (auto* i = std::get_if<int>(&v)) return std::to_string(*i);
    if (auto* d = std::get_if<double>(&v)) return number(*d);
    if (auto* t = std::get_if<std::string>(&v)) return *t;
    if (auto* v3 = std::get_if<glm::dvec3>(&v)) return vecText(&v3->x, 3);
    const glm::dvec4& v4 = std::get<glm::dvec4>(v);
    return vecText(&v4.x, 4);
}

std::optional<SettingValue> parseSettingValue(const SettingSpec& s, std::string_view text, std::string* why) {
    auto fail = [&](std::string w) -> std::optional<SettingValue> {
        if (why) *why = std::move(w);
        return std::nullopt;
    };
    const std::string_view t = trim(text);
    SettingValue v;
    switch (s.type) {
    case SettingType::Bool:
        if (t == "true" || t == "on" || t == "1") v = true;
        else if (t == "false" || t == "off" || t == "0") v = false;
        else return fail("true or false");
        break;
    case SettingType::Int: {
        int i = 0;
        const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), i);
        if (ec != std::errc() || p != t.data() + t.size()) return fail("an integer " + s.rangeText());
        v = i;
        break;
    }
    case SettingType::Double: {
        double d = 0;
        if (!parseDouble(t, d)) return fail("a number " + s.rangeText());
        v = d;
        break;
    }
    case SettingType::Choice: {
        const std::vector<std::string> c = s.choices();
        if (std::find(c.begin(), c.end(), t) == c.end()) return fail("one of " + s.rangeText());
        v = std::string(t);
        break;
    }
    case SettingType::Path: v = std::string(t); break;
    case SettingType::Vec3: {
        glm::dvec3 x(0.0);
        if (!parseComponents(t, &x.x, 3)) return fail("three numbers x,y,z " + s.rangeText());
        v = x;
        break;
    }
    case SettingType::Rgba: {
        glm::dvec4 x(0.0);
        if (!parseComponents(t, &x.x, 4)) return fail("four numbers r,g,b,a " + s.rangeText());
        v = x;
        break;
    }
    }
    try {
        checkSettingValue(s, v, "<value>");
    } catch (const InputError&) {
        return fail("a value " + s.rangeText());
    }
    return v;
}

void checkSettingValue(const SettingSpec& s, const SettingValue& v, const std::string& source, int dims) {
    const std::string key = "settings." + std::string(s.key);
    auto bad = [&] { throw InputError(source, key, s.rangeText(), found(s, v)); };
    auto inRange = [&](double x) { return std::isfinite(x) && x >= s.min && x <= s.max; };
    switch (s.type) {
    case SettingType::Int: {
        const int i = std::get<int>(v);
        if (s.zeroMeansOff && i == 0) return;
        if (!inRange(double(i))) bad();
        if (s.belowDims && dims > 0 && i >= dims)
            throw InputError(source, key, "a dimension in [0, " + std::to_string(dims) + ")", std::to_string(i));
        return;
    }
    case SettingType::Double:
        if (!inRange(std::get<double>(v))) bad();
        return;
    case SettingType::Vec3:
        for (int c = 0; c < 3; ++c)
            if (!inRange(std::get<glm::dvec3>(v)[c])) bad();
        return;
    case SettingType::Rgba:
        for (int c = 0; c < 4; ++c)
            if (!inRange(std::get<glm::dvec4>(v)[c])) bad();
        return;
    case SettingType::Choice: {
        const std::vector<std::string> c = s.choices();
        if (std::find(c.begin(), c.end(), std::get<std::string>(v)) == c.end()) bad();
        return;
    }
    default: return;
    }
}

json settingsToJson(const RenderSettings& r) {
    json out = json::object(), full = json::object();
    for (const SettingSpec& s : settingsSchema()) {
        const SettingValue v = s.get(r);
        json j;
        if (auto* b = std::get_if<bool>(&v)) j = *b;
        else if (auto* i = std::get_if<int>(&v)) j = *i;
        else if (auto* d = std::get_if<double>(&v)) j = *d;
        else if (auto* t = std::get_if<std::string>(&v)) j = *t;
        else if (auto* v3 = std::get_if<glm::dvec3>(&v)) j = json::array({v3->x, v3->y, v3->z});
        else {
            const glm::dvec4& v4 = std::get<glm::dvec4>(v);
            j = json::array({v4.x, v4.y, v4.z, v4.w});
        }
        (s.fullData() ? full : out)[std::string(s.jsonKey())] = std::move(j);
    }
    out["full_data"] = std::move(full);
    return out;
}

namespace {

// Reads the keys of `o` that the schema declares for one object (top level or full_data): the
// reader checks each value's type and range as it reads (naming the key path); the rules between
// settings (0-or-range, clip_min ≤ clip_max) are RenderSettings::validate's, called once at the end.
void readObject(StrictObject& o, RenderSettings& r, bool fullData) {
    for (const SettingSpec& s : settingsSchema()) {
        if (s.fullData() != fullData) continue;
        const std::string k(s.jsonKey());
        if (!o.has(k)) continue;
        switch (s.type) {
        case SettingType::Bool: s.set(r, o.boolean(k, false)); break;
        case SettingType::Int: {
            // The range check (0 = off, < D) is checkSettingValue's; the reader checks the type.
            const int i = o.integer(k, s.zeroMeansOff ? 0 : int(s.min), int(s.max));
            s.set(r, i);
            break;
        }
        case SettingType::Double: s.set(r, o.number(k, s.min, s.max)); break;
        case SettingType::Vec3: s.set(r, o.vec3(k, s.min, s.max)); break;
        case SettingType::Rgba: s.set(r, o.vec4(k, s.min, s.max, glm::dvec4(0.0))); break;
        case SettingType::Path: s.set(r, o.string(k)); break;
        case SettingType::Choice: {
            const std::string t = o.string(k);
            const std::vector<std::string> c = s.choices();
            if (std::find(c.begin(), c.end(), t) == c.end()) o.fail(k, s.rangeText(), "\"" + t + "\"");
            s.set(r, t);
            break;
        }
        }
    }
}

} // namespace

RenderSettings settingsFromJson(StrictObject o) {
    RenderSettings r;
    readObject(o, r, false);
    if (o.has("full_data")) {
        StrictObject f = o.object("full_data");
        const std::string preset = f.string("preset", "default");
        if (preset == "default")
            r.fullData = FullDataParams::defaults();
        else if (preset == "reference")
            r.fullData = FullDataParams::reference();
        else
            f.fail("preset", "\"default\" or \"reference\"", "\"" + preset + "\"");
        readObject(f, r, true);
        f.finish();
    }
    o.finish();
    r.validate(o.file());
    return r;
}

void applySettingAssignment(RenderSettings& r, std::string_view assignment, const std::string& source) {
    const std::size_t eq = assignment.find('=');
    if (eq == std::string_view::npos)
        throw InputError(source, "assignment", "key=value", std::string(assignment));
    const std::string key(trim(assignment.substr(0, eq)));
    const std::string_view text = assignment.substr(eq + 1);
    if (key == "full_data.preset") {
        const std::string_view t = trim(text);
        if (t == "default")
            r.fullData = FullDataParams::defaults();
        else if (t == "reference")
            r.fullData = FullDataParams::reference();
        else
            throw InputError(source, "settings.full_data.preset", "default | reference", std::string(t));
        return;
    }
    const SettingSpec* s = findSetting(key);
    if (!s) {
        std::string keys;
        for (const SettingSpec& x : settingsSchema()) keys += (keys.empty() ? "" : ", ") + std::string(x.key);
        throw InputError(source, "key", "a setting key (" + keys + ", full_data.preset)", key);
    }
    std::string why;
    const std::optional<SettingValue> v = parseSettingValue(*s, text, &why);
    if (!v) throw InputError(source, "settings." + key, why, std::string(trim(text)));
    s->set(r, *v);
}

nlohmann::json settingsSchemaJson() {
    json modes = json::array(), settings = json::array();
    for (const ModeInfo& m : modeTable()) modes.push_back(std::string(m.name));
    const json defaults = settingsToJson(RenderSettings{});
    for (const SettingSpec& s : settingsSchema()) {
        json e = {{"key", std::string(s.key)}, {"type", std::string(settingTypeName(s.type))}};
        if (s.type == SettingType::Int || s.type == SettingType::Double || s.type == SettingType::Vec3 ||
            s.type == SettingType::Rgba) {
            e["min"] = s.min;
            e["max"] = s.max;
        }
        if (s.zeroMeansOff) e["zero_means_off"] = true;
        if (s.belowDims) e["below_dims"] = true;
        if (s.type == SettingType::Choice) e["choices"] = s.choices();
        e["default"] = s.fullData() ? defaults.at("full_data").at(std::string(s.jsonKey()))
                                    : defaults.at(std::string(s.key));
        settings.push_back(std::move(e));
    }
    return {{"modes", modes}, {"settings", settings}, {"presets", {"default", "reference"}}};
}

std::string settingsMarkdownTable() {
    auto cell = [](std::string t) {
        for (std::size_t i = 0; (i = t.find('|', i)) != std::string::npos; i += 2) t.insert(i, 1, '\\');
        return t;
    };
    std::ostringstream o;
    o << "| key | type | default | range / values | modes | meaning |\n|---|---|---|---|---|---|\n";
    for (const SettingSpec& s : settingsSchema()) {
        std::string modes;
        for (std::string_view m : s.modes()) modes += (modes.empty() ? "" : ", ") + std::string(m);
        std::string def = formatSettingValue(s, s.defaultValue());
        if (s.type == SettingType::Choice || s.type == SettingType::Path) def = "`\"" + def + "\"`";
        o << "| `" << s.key << "` | " << settingTypeName(s.type) << " | " << def << " | " << cell(s.rangeText())
          << " | " << (modes.empty() ? "all" : modes) << " | " << cell(std::string(s.tooltip)) << " |\n";
    }
    return o.str();
}

} // namespace mvr
