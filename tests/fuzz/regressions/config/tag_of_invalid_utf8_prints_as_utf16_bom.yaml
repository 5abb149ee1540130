!þÿÿÿy -rynf
