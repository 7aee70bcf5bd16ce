// Species ids carried by every particle: the two free species and the rough wall's fixed ones.
#pragma once

namespace dem {

constexpr int kSmall = 0, kLarge = 1, kWall = -1;

}  // namespace dem
