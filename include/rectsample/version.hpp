// rectsample/version.hpp
#pragma once
#define RECTSAMPLE_VERSION_MAJOR 0
#define RECTSAMPLE_VERSION_MINOR 1
#define RECTSAMPLE_VERSION_PATCH 0
#define RECTSAMPLE_VERSION "0.1.0"
