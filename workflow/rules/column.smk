# placeholder: filled by the column work
