#include "layer/lower/context.h"
namespace serlayer::lower {
void lowerPrologue(Ctx&, bool) {}
}
