// Source files, locations and macro-expansion records.
#include "compiler/source.h"

namespace mortar {

SourceManager::SourceManager() {
    m_files.push_back(std::make_unique<SourceFile>(SourceFile{"<command line>", "", {0}, false}));
    m_expansions.push_back(Expansion{"", SourceLoc{}});
}

uint32_t SourceManager::add_file(std::string path, std::string text, bool on_disk) {
    auto f = std::make_unique<SourceFile>();
    f->on_disk = on_disk;
    f->path = std::move(path);
    f->text = std::move(text);
    f->line_starts.push_back(0);
    for (size_t i = 0; i < f->text.size(); ++i)
        if (f->text[i] == '\n') f->line_starts.push_back(static_cast<uint32_t>(i + 1));
    m_files.push_back(std::move(f));
    return static_cast<uint32_t>(m_files.size() - 1);
}

uint32_t SourceManager::add_expansion(std::string name, SourceLoc use_site) {
    m_expansions.push_back(Expansion{std::move(name), use_site});
    return static_cast<uint32_t>(m_expansions.size() - 1);
}

std::string_view SourceManager::line_text(uint32_t file, uint32_t line) const {
    if (file >= m_files.size()) return {};
    const SourceFile& f = *m_files[file];
    if (line == 0 || line > f.line_starts.size()) return {};
    size_t begin = f.line_starts[line - 1];
    size_t end = line < f.line_starts.size() ? f.line_starts[line] - 1 : f.text.size();
    std::string_view s(f.text);
    s = s.substr(begin, end - begin);
    if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
    return s;
}

SourceLoc SourceManager::user_loc(SourceLoc loc) const {
    while (loc.expansion != 0 && loc.expansion < m_expansions.size())
        loc = m_expansions[loc.expansion].use_site;
    return loc;
}

}  // namespace mortar
