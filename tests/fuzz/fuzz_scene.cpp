// Scene JSON and its validation: parse, read the scene (sceneFromJson), validate the settings for a
// D from 1 to 8 (checkSceneData's part that needs no files), and as an oracle save and read it
// again: the description must come back the same (sceneToJson ∘ sceneFromJson is the identity).
#include "FuzzCommon.h"
#include "core/Scene.h"

#include <nlohmann/json.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(data, data + size);
    } catch (const nlohmann::json::exception&) {
        return 0; // loadScene turns these into InputError "<syntax>"
    }
    mvr::fuzz::expectInputErrorOnly([&] {
        const mvr::Scene s = mvr::sceneFromJson(j, "fuzz.json");
        s.settings.validate("fuzz.json", 1 + int(size % 8));
        const mvr::Scene back = mvr::sceneFromJson(nlohmann::json::parse(mvr::sceneToJson(s).dump()), "back.json");
        if (!back.sameDescription(s)) std::abort();
    });
    return 0;
}
