"""Learning from one demonstration (paper §III): CHAMP segmentation (:mod:`.segment`), the
replay that scores θ by BC loss (:mod:`.replay`), CMA-ES per context (:mod:`.optimize`),
and the context classifier with its features and training (:mod:`.features`,
:mod:`.classifier`, :mod:`.context`)."""
