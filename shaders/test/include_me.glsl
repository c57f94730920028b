// Included by test/fill.comp (unit tests): proves include expansion in the embedded library.
uint fillValue(uint index) {
    return index * 3u + 7u;
}
