// Empty stand-in: Debian's libliggghts-dev does not ship the generated style_rolling_model.h; fix_wall_gran.h needs it only for model constants (no class layout depends on it). See docs/contacts.md.
