# The belief follows the latest accepted perception, link by link: a link seen in $this is
# believed at its bin there; a link $this did not see keeps the bin it was last seen at.
# The belief is its own named graph (scene:belief) and the perception is read from its own
# (named by the perception), so the update costs the same with 1 or 1,000 perceptions
# stored; one update request, applied as one transaction.
PREFIX ap: <http://artiplan.org/ontology#>
PREFIX scene: <http://artiplan.org/scene#>
DELETE { GRAPH scene:belief { ?link ap:believedBin ?old ; ap:believedFrom ?was . } }
WHERE {
    GRAPH $this { $this ap:orientation ?o . ?o ap:ofLink ?link ; ap:bin [] . }
    GRAPH scene:belief { ?link ap:believedBin ?old ; ap:believedFrom ?was . }
} ;
INSERT { GRAPH scene:belief { ?link ap:believedBin ?bin ; ap:believedFrom $this . } }
WHERE { GRAPH $this { $this ap:orientation ?o . ?o ap:ofLink ?link ; ap:bin ?bin . } }
