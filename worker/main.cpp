// furrow-worker: placeholder until the service lands.
#include <cstdio>

int main() {
  std::puts("furrow-worker: not yet implemented");
  return 1;
}
