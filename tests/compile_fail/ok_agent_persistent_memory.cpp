// The README's agent keeps its memory on disk: PersistentMemory is an AgentMemory (it has layout()).
#include <feeler/agent.hpp>
#include <feeler/memory/persistent_memory.hpp>

static_assert(feeler::AgentMemory<feeler::PersistentMemory<>>);
using DiskAgent = feeler::Agent<feeler::RecommendedDescriptor, feeler::PersistentMemory<>>;
static_assert(sizeof(DiskAgent) > 0);

int main() {}
