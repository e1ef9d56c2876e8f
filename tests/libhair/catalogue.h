#pragma once

// The catalogue of broken inputs (tests/catalogue/MANIFEST.tsv, written by
// tests/catalogue/make_catalogue.py): its entries, read for the libhair and the app tests.

#include <fstream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace hair::test {

//! One line of MANIFEST.tsv.
struct CatalogueEntry
{
    std::string file;      //!< relative to the catalogue folder
    std::string kind;      //!< "mesh", "style" or "hair"
    std::string expected;  //!< an exception type of hair/base/errors.h, or "ok"
    std::string substring; //!< the message must contain it; for "ok", `;`-separated conditions
    std::string description;

    bool ok() const { return expected == "ok"; }
    //! A test name: the file with every character that is not a letter or digit made `_`.
    std::string name() const
    {
        std::string n = file;
        for (char& c : n)
            if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9')))
                c = '_';
        return n;
    }
};

//! GoogleTest prints a parameter by its file name.
inline void PrintTo(const CatalogueEntry& e, std::ostream* os)
{
    *os << e.file;
}

//! The catalogue folder's entries, in manifest order. Lines starting with `#` are comments.
//! \throw std::runtime_error naming the manifest and line for a malformed line.
inline std::vector<CatalogueEntry> read_catalogue(const std::string& folder)
{
    const std::string manifest = folder + "/MANIFEST.tsv";
    std::ifstream in(manifest);
    if (!in)
        throw std::runtime_error(manifest + ": cannot open");
    std::vector<CatalogueEntry> entries;
    std::string line;
    for (int number = 1; std::getline(in, line); ++number)
    {
        if (line.empty() || line[0] == '#')
            continue;
        std::vector<std::string> fields;
        std::size_t start = 0;
        for (std::size_t tab; (tab = line.find('\t', start)) != std::string::npos; start = tab + 1)
            fields.push_back(line.substr(start, tab - start));
        fields.push_back(line.substr(start));
        if (fields.size() != 5)
            throw std::runtime_error(manifest + ":" + std::to_string(number) + ": " +
                                     std::to_string(fields.size()) + " fields, expected 5");
        entries.push_back({fields[0], fields[1], fields[2], fields[3], fields[4]});
    }
    return entries;
}

} // namespace hair::test
