"""The paper's experiments: closed-loop evaluation (:mod:`.evaluate`), the tables
(:mod:`.report`), the figures (:mod:`.plots`) and the main job that runs both experiments
end to end (:mod:`.experiment`)."""
