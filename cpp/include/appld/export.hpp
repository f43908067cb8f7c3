// Symbol visibility: the library is built with hidden visibility; APPLD_API marks
// the classes and functions that form the public C++ and C interface.
#pragma once

#if defined(_WIN32)
#if defined(APPLD_BUILDING_LIBRARY)
#define APPLD_API __declspec(dllexport)
#else
#define APPLD_API __declspec(dllimport)
#endif
#else
#define APPLD_API __attribute__((visibility("default")))
#endif
