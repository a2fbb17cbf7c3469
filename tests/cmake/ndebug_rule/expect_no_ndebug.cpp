// Compiled as code that includes Simbody headers: Debian's Simbody is built without NDEBUG.
#ifdef NDEBUG
#error "NDEBUG is defined for code that includes Simbody headers"
#endif
int main() { return 0; }
