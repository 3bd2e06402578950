#include <gtest/gtest.h>

#include <voxnav/builders/box_script.h>

// The apartment's test is added with the dataset.
