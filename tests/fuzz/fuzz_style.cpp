// libFuzzer target: parse_style on arbitrary text. A broken document must end in a
// hair::DocumentException; anything else is a finding. A document that parses must serialise
// and parse back to the same document (what Hair Studio saves, it can open).

#include <string>

#include "fuzz_input_file.h"
#include "hair/base/errors.h"
#include "hair/style/style_document.h"
#include "hair/style/style_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    const std::string text(reinterpret_cast<const char*>(data), size);
    hair::StyleDocument doc;
    try
    {
        doc = hair::parse_style(text, "fuzz.json");
    }
    catch (const hair::DocumentException&)
    {
        return 0;
    }
    const std::string saved = hair::serialize_style(doc);
    const hair::StyleDocument again = hair::parse_style(saved, "saved.json");
    HAIR_FUZZ_CHECK(again == doc);
    HAIR_FUZZ_CHECK(hair::serialize_style(again) == saved);
    return 0;
}
