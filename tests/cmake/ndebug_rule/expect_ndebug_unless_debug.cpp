// Compiled as code that does not include Simbody headers: NDEBUG in every build type but Debug.
#if IDLEARN_EXPECT_NDEBUG && !defined(NDEBUG)
#error "NDEBUG is missing in an optimised build type"
#elif !IDLEARN_EXPECT_NDEBUG && defined(NDEBUG)
#error "NDEBUG is defined in Debug"
#endif
int main() { return 0; }
