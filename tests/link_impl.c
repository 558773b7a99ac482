/* make test-link: the implementation compiled as C (-std=c99), to be linked
 * into the C++ program tests/link_user.cpp, which only includes the header. */
#define PHOTOROD_IMPLEMENTATION
#include "../photorod.h"
