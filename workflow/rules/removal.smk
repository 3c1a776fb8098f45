# placeholder: filled by the removal work
