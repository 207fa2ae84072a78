# scene model, loader, textures, shapes
