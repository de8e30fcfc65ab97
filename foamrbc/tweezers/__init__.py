"""The optical-tweezers scene: the seed's 3D membrane validation against Mills et al. (2004)."""
