// Being written (issue 26).
#include <gtest/gtest.h>
