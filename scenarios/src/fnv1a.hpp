#pragma once
// FNV-1a, 64-bit: the checkpoint's checksum and the fingerprints of a case's inputs and of the
// scene a run was built on. Internal to scenarios/.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

namespace debrisflow {

struct Fnv1a {
    static constexpr std::uint64_t kOffset = 14695981039346656037ull;  // the standard offset basis
    std::uint64_t h = kOffset;
    void add(const char* p, std::size_t n) {
        for (std::size_t k = 0; k < n; ++k) h = (h ^ static_cast<unsigned char>(p[k])) * 1099511628211ull;
    }
    void add(const std::string& s) { add(s.data(), s.size() + 1); }  // with its end, so "ab" + "c" != "a" + "bc"
    template <class T> void add_value(const T& v) {  // a number's bytes as stored
        char b[sizeof(T)];
        std::memcpy(b, &v, sizeof v);
        add(b, sizeof b);
    }
    std::string hex() const {
        char s[17];
        std::snprintf(s, sizeof s, "%016llx", static_cast<unsigned long long>(h));
        return s;
    }
};

}  // namespace debrisflow
