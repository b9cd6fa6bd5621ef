// Print the names of the methods the rectsample_rect plugin offers (the registry's entries that
// run on JIT arrays, rectsample/methods.hpp), one per line: <build>/methods.txt, which
// rectsample_mitsuba.py reads.
#include <rectsample/methods.hpp>

#include <cstdio>

int main() {
    rectsample::methods::for_each([](auto m) {
        if constexpr (decltype(m)::packets) std::printf("%s\n", decltype(m)::name);
    });
    return 0;
}
