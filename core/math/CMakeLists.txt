# math/: types.h and rotations.h are header-only; random.h has its ziggurat tables in random.cc.
target_sources(aerosens_core PRIVATE random.cc)
