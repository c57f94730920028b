#pragma once
// Reads the benchmark CSVs back in the tests: header and rows, quoted fields unquoted.
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace mvr::test {

inline std::vector<std::string> csvFields(const std::string& line) {
    std::vector<std::string> out(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted) {
            if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
                out.back() += '"';
                ++i;
            } else if (c == '"') {
                quoted = false;
            } else {
                out.back() += c;
            }
        } else if (c == '"') {
            quoted = true;
        } else if (c == ',') {
            out.emplace_back();
        } else {
            out.back() += c;
        }
    }
    return out;
}

struct CsvTable {
    std::vector<std::string> header;
    std::vector<std::map<std::string, std::string>> rows;
    std::vector<std::size_t> fieldCounts; // per row, to check against the header
};

inline CsvTable readCsv(const std::filesystem::path& file) {
    CsvTable t;
    std::ifstream in(file);
    std::string line;
    if (!std::getline(in, line)) return t;
    t.header = csvFields(line);
    while (std::getline(in, line)) {
        const std::vector<std::string> f = csvFields(line);
        t.fieldCounts.push_back(f.size());
        std::map<std::string, std::string> row;
        for (std::size_t i = 0; i < f.size() && i < t.header.size(); ++i) row[t.header[i]] = f[i];
        t.rows.push_back(std::move(row));
    }
    return t;
}

} // namespace mvr::test
