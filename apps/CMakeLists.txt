add_subdirectory(sphdrp)
